// The truth JSON reader. An accepted truth, written and read again, must write the same text.
#include "armature/synth/truth.h"
#include "fuzz.h"

using namespace armature;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  synth::Truth truth;
  if (!fuzz::accepts([&] { truth = synth::parse_truth_json(fuzz::text_of(data, size), fuzz::kSource); })) return 0;
  const std::string once = synth::truth_to_json(truth).dump();
  const std::string twice = synth::truth_to_json(synth::parse_truth_json(once, "written truth")).dump();
  if (once != twice) fuzz::fail("the truth written does not read back the same:\n" + once + "\n" + twice);
  return 0;
}
