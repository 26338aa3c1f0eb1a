// `armature`: extract articulated models from 2D trajectories, and the harness around it.
#include "commands.h"

#include "armature/types.h"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{
      "armature — rigid parts, joints and kinematic trees from 2D feature-point trajectories\n"
      "(Artner, Ion & Kropatsch, \"Spatio-Temporal Extraction of Articulated Models in a Graph\n"
      "Pyramid\", GbRPR 2011). Lengths are pixels, angles radians, time frames."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "armature " ARMATURE_VERSION);
  armature::cli::add_extract_command(app);
  armature::cli::add_synth_command(app);
  armature::cli::add_overlay_command(app);
  armature::cli::add_score_command(app);
  armature::cli::add_sweep_command(app);
  armature::cli::add_gate_command(app);
  armature::cli::add_hopkins_command(app);
  armature::cli::add_track_command(app);
  armature::cli::add_label_command(app);
  armature::cli::add_convert_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and --version exit 0; a usage error 2 (CLI11's own codes, 104–114, say which rule
    // failed, which its message says too), bad input 1.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const armature::Error& e) {
    std::cerr << "armature: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
