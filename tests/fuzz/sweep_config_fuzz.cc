// The sweep config reader, and the plan of an accepted config (whose size the reader bounds).
#include "armature/eval/sweep.h"
#include "armature/json.h"
#include "fuzz.h"

using namespace armature;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  eval::SweepConfig config;
  if (!fuzz::accepts([&] { config = eval::parse_sweep_config(parse_json(fuzz::text_of(data, size), fuzz::kSource), fuzz::kSource); })) {
    return 0;
  }
  const std::vector<eval::Run> plan = eval::plan_runs(config);
  if (plan.empty()) fuzz::fail("an accepted sweep with no runs");
  for (const eval::Run& r : plan) {
    if (r.scene < 0 || r.scene >= static_cast<int>(config.scenes.size())) fuzz::fail("a run of no scene");
    for (const eval::MethodSpec& m : config.methods) {
      if (m.kind == eval::MethodKind::kExtract || m.kind == eval::MethodKind::kSsc ||
          m.kind == eval::MethodKind::kBaselineTriangles) {
        if (!eval::method_options(m, r).validate().empty()) fuzz::fail("a run with invalid options: " + m.name);
      }
    }
  }
  return 0;
}
