// Command-line flags made from a settings table: `--KEY` (underscores as dashes) for each setting,
// its help, unit, range and default from the table, its value checked by the table as it is
// applied. A flag setting is `--KEY` / `--no-KEY`.
#pragma once

#include "armature/settings.h"
#include "armature/types.h"

#include <CLI/CLI.hpp>

#include <string>

namespace armature::cli {

// The text of a value for --help: numbers and choices as written, flags true/false.
std::string default_text(const Json& value);

// Runs `apply`; a setting it refuses (out of range, not a number, no such choice) is a usage
// error, as CLI11's own checks are: exit status 2, not 1 (main.cc).
template <typename Apply>
void usage_error_of(const Apply& apply) {
  try {
    apply();
  } catch (const Error& e) {
    throw CLI::ValidationError(e.what());
  }
}

// Adds the table's settings to `cmd`; each is applied to *options when given, after the callbacks
// of options added before it (so that a preset such as --paper, added first, can be refined).
// `only_results` leaves out the settings that do not change results.
template <typename Options>
void add_setting_flags(CLI::App* cmd, const SettingsTable<Options>& table, Options* options,
                       const std::string& group = "Settings", bool only_results = false) {
  const Options defaults{};
  for (const Setting<Options>& s : table) {
    if (only_results && !s.changes_result) continue;
    const std::string key = s.key, where = cmd->get_name() + " " + s.flag();
    const std::string help = describe_setting(s) + " [default: " + default_text(s.get(defaults)) + "]";
    CLI::Option* opt = nullptr;
    if (s.type == SettingType::kFlag) {
      const std::string negated = "--no-" + s.flag().substr(2);
      opt = cmd->add_flag_function(
          s.flag() + ",!" + negated,
          [t = &table, key, where, options](std::int64_t count) {
            usage_error_of([&] { apply_setting(*t, key, Json(count > 0), where, options); });
          },
          help);
    } else {
      opt = cmd->add_option_function<std::string>(
          s.flag(),
          [t = &table, key, where, options](const std::string& text) {
            usage_error_of([&] { apply_setting_text(*t, key, text, where, options); });
          },
          help);
      opt->type_name(s.type == SettingType::kChoice ? "NAME" : s.type == SettingType::kInteger ? "INT" : "NUMBER");
    }
    opt->group(group);
  }
}

// `-j,--threads N`: worker threads, 0 (the default) for every core, as everywhere; *threads is
// the count given.
void add_threads_flag(CLI::App* cmd, int* threads, const std::string& what);

}  // namespace armature::cli
