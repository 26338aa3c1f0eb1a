// The model JSON reader. An accepted model, written and read again, must write the same text.
#include "armature/model_json.h"
#include "fuzz.h"

using namespace armature;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Model model;
  if (!fuzz::accepts([&] { model = parse_model_json(fuzz::text_of(data, size), fuzz::kSource); })) return 0;
  const std::string once = model_to_json(model, false).dump();
  const std::string twice = model_to_json(parse_model_json(once, "written model"), false).dump();
  if (once != twice) fuzz::fail("the model written does not read back the same:\n" + once + "\n" + twice);
  return 0;
}
