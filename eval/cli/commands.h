// Subcommands of the `armature` command line tool. Each adds itself to the app and runs when
// chosen; errors reach main() as armature::Error and become a message and exit status 1.
#pragma once

#include <CLI/CLI.hpp>

namespace armature::cli {

void add_extract_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_overlay_command(CLI::App& app);
void add_score_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_gate_command(CLI::App& app);
void add_hopkins_command(CLI::App& app);

}  // namespace armature::cli
