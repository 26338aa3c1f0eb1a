// Subcommands of the `armature` command line tool. Each adds itself to the app and runs when
// chosen; errors reach main() as armature::Error and become a message and exit status 1.
#pragma once

#include "armature/types.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace armature::cli {

// A subcommand of `app` whose arguments are parsed into an Args that `run` then takes.
template <typename Args>
std::pair<CLI::App*, std::shared_ptr<Args>> add_command(CLI::App& app, const std::string& name,
                                                        const std::string& help, void (*run)(const Args&)) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->callback([args, run] { run(*args); });
  return {cmd, args};
}

// Where a command's summary goes: standard output, or standard error when its output file is
// "-" (standard output), so that the two do not mix.
inline std::ostream& summary_stream(const std::string& output) { return output == "-" ? std::cerr : std::cout; }

// --only: the items of `all` that `names` name (`name_of(item)`), in the order named, each once.
// A name that no item has is an Error: `unknown` and the name, then the known names after
// `known`, in parentheses.
template <class T, class NameOf>
std::vector<T> only_named(const std::vector<T>& all, const std::vector<std::string>& names, const NameOf& name_of,
                          const std::string& unknown, const std::string& known) {
  std::vector<T> chosen;
  auto named = [&](const std::vector<T>& in, const std::string& name) {
    return std::find_if(in.begin(), in.end(), [&](const T& x) { return name_of(x) == name; });
  };
  for (const std::string& name : names) {
    const auto at = named(all, name);
    if (at == all.end()) {
      std::string list;
      for (const T& x : all) list += (list.empty() ? "" : ", ") + name_of(x);
      throw Error(unknown + name + " (" + known + " " + list + ")");
    }
    if (named(chosen, name) == chosen.end()) chosen.push_back(*at);
  }
  return chosen;
}

void add_extract_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_overlay_command(CLI::App& app);
void add_score_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_gate_command(CLI::App& app);
void add_hopkins_command(CLI::App& app);
void add_track_command(CLI::App& app);
void add_label_command(CLI::App& app);
void add_convert_command(CLI::App& app);

}  // namespace armature::cli
