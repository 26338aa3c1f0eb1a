// The non-template part of the flags made from settings tables.
#include "settings_flags.h"

#include "armature/extract.h"

namespace armature::cli {

std::string default_text(const Json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  return settings_detail::text(value.is_number_integer() ? SettingType::kInteger : SettingType::kReal, value);
}

void add_threads_flag(CLI::App* cmd, int* threads, const std::string& what) {
  const Setting<ExtractOptions>& s = *find_setting(extract_settings(), "threads");
  *threads = 0;
  cmd->add_option("-j" + std::string(",") + s.flag(), *threads,
                  "Worker threads for " + what + " (0: every core), in " + s.range.text() +
                      "; the results do not depend on it [default: 0]")
      ->check(CLI::Range(static_cast<int>(s.range.lo), static_cast<int>(s.range.hi)));
}

}  // namespace armature::cli
