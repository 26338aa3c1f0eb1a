// The gate's baseline reader. An accepted baseline, written and read again, must write the same
// text.
#include "armature/eval/gate.h"
#include "armature/json.h"
#include "fuzz.h"

using namespace armature;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  eval::GateBaseline baseline;
  if (!fuzz::accepts([&] { baseline = eval::parse_gate_baseline(parse_json(fuzz::text_of(data, size), fuzz::kSource), fuzz::kSource); })) {
    return 0;
  }
  const std::string once = eval::baseline_to_json(baseline).dump();
  const std::string twice = eval::baseline_to_json(eval::parse_gate_baseline(parse_json(once, "written"), "written")).dump();
  if (once != twice) fuzz::fail("the baseline written does not read back the same:\n" + once + "\n" + twice);
  return 0;
}
