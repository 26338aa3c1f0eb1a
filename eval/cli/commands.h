// Subcommands of the `armature` command line tool. Each adds itself to the app and runs when
// chosen; errors reach main() as armature::Error and become a message and exit status 1.
#pragma once

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <utility>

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
