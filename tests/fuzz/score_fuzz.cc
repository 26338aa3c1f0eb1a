// score() of a fuzzed model against a fuzzed truth: the bytes up to the first NUL are the truth
// JSON, the rest the model JSON. When both are accepted, scoring must not fail other than by an
// Error naming what does not fit, and the fractions it reports must lie in [0, 1].
#include "armature/eval/score.h"
#include "armature/model_json.h"
#include "armature/synth/truth.h"
#include "fuzz.h"

#include <cmath>

using namespace armature;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = fuzz::text_of(data, size);
  const size_t nul = text.find('\0');
  if (nul == std::string::npos) return 0;
  synth::Truth truth;
  Model model;
  if (!fuzz::accepts([&] { truth = synth::parse_truth_json(text.substr(0, nul), fuzz::kSource); })) return 0;
  if (!fuzz::accepts([&] { model = parse_model_json(text.substr(nul + 1), fuzz::kSource); })) return 0;
  eval::Metrics m;
  try {
    m = eval::score(truth, model);
  } catch (const Error&) {
    return 0;  // the model does not fit the truth (other points or frames): refused with a message
  }
  const auto fraction = [](double v) { return std::isnan(v) || (v >= 0 && v <= 1); };
  if (!fraction(m.grouping.misclassification) || !fraction(m.grouping.unassigned) || !fraction(m.grouping.split) ||
      !fraction(m.grouping.mixed)) {
    fuzz::fail("a grouping fraction outside [0, 1]");
  }
  // The misclassified points are unassigned, split off or mixed in, each counted once.
  if (m.grouping.split + m.grouping.mixed > m.grouping.misclassification + 1e-12 ||
      m.grouping.misclassification > m.grouping.unassigned + m.grouping.split + m.grouping.mixed + 1e-12) {
    fuzz::fail("the misclassification's shares do not add up");
  }
  return 0;
}
