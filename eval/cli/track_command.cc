// `armature track VIDEO -o tracks.csv`: KLT tracks of a video or a folder of frames, and
// `armature label TRACKS --truth T --maps DIR -o truth.json`: their truth from a rendered video's
// label maps, so that they can be scored.
#include "commands.h"
#include "settings_flags.h"

#include "armature/json.h"
#include "armature/synth/render.h"
#include "armature/track.h"
#include "armature/trajectories_io.h"

#include <unistd.h>

#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct TrackArgs {
  std::string input, output;
  TrackOptions options;
  bool quiet = false;
};

void run_track(const TrackArgs& args) {
  const bool bar = !args.quiet && ::isatty(STDERR_FILENO);
  auto progress = [bar](int done, int total) {
    if (!bar) return;
    std::cerr << "\rtracking frame " << done;
    if (total > 0) {
      const int width = 30, filled = width * std::min(done, total) / total;
      std::cerr << " of " << total << " [" << std::string(filled, '#') << std::string(width - filled, ' ') << "]";
    }
    std::cerr << std::flush;
  };
  TrackCounts counts;
  const Trajectories tracks = [&] {
    try {
      return track_video(args.input, args.options, &counts, progress);
    } catch (...) {
      if (bar) std::cerr << "\n";
      throw;
    }
  }();
  if (bar) std::cerr << "\n";
  write_trajectories_csv(tracks, args.output);
  int complete = 0;
  for (int i = 0; i < tracks.num_points(); ++i) complete += tracks.seen_frames(i) == tracks.num_frames;
  summary_stream(args.output) << args.input << ": " << counts.frames << " frames; tracks started " << counts.started << ", lost "
            << counts.lost << ", kept " << counts.kept << " (at least " << args.options.min_length
            << " frames), of which " << complete << " are seen in every frame\nwrote " << args.output << "\n";
}

struct LabelArgs {
  std::string tracks, truth, maps, output;
  double share = 0.9;
};

void run_label(const LabelArgs& args) {
  const synth::Truth truth = synth::read_truth_json(args.truth);
  const Trajectories tracks = read_trajectories(args.tracks);
  const synth::Truth labelled = synth::label_tracks_from_maps(truth, tracks, args.maps, args.share);
  write_text_file_atomic(args.output, synth::truth_to_json(labelled).dump(1) + "\n");
  int link = 0, background = 0, outlier = 0;
  for (const synth::TruthPoint& p : labelled.points) {
    link += p.kind == synth::PointKind::kLink;
    background += p.kind == synth::PointKind::kBackground;
    outlier += p.kind == synth::PointKind::kOutlier;
  }
  summary_stream(args.output) << args.tracks << ": " << link << " tracks on links, " << background << " on the background, "
            << outlier << " on no one part in " << args.share * 100 << " % of their frames (outliers)\nwrote "
            << args.output << "\n";
}

}  // namespace

void add_track_command(CLI::App& app) {
  const auto [cmd, args] = add_command<TrackArgs>(
      app, "track", "Track feature points through a video (any file OpenCV reads) or a folder of "
                    "numbered images with KLT: Shi-Tomasi corners, pyramidal Lucas-Kanade, a "
                    "forward-backward check, new corners where tracks were lost. Writes a "
                    "trajectories CSV with a row per point and frame seen (nothing on error).",
                    run_track);
  cmd->add_option("input", args->input, "Video file or folder of frames")->required();
  cmd->add_option("-o,--output", args->output, "Trajectories CSV to write")->required();
  add_setting_flags(cmd, track_settings(), &args->options);
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar");
}

void add_label_command(CLI::App& app) {
  const auto [cmd, args] = add_command<LabelArgs>(
      app, "label", "The truth JSON for tracks found in a video that armature synth --render made: "
                    "each track is the part under most of its positions in the label maps, so "
                    "armature score can score a model of them",
                    run_label);
  cmd->add_option("tracks", args->tracks, "Trajectories CSV (from armature track)")->required();
  cmd->add_option("--truth", args->truth, "The scene's truth JSON (from armature synth)")->required();
  cmd->add_option("--maps", args->maps, "The rendered label maps (DIR/labels of synth --render)")->required();
  cmd->add_option("--share", args->share, "Least share of a track's frames on one part, else an outlier")
      ->check(CLI::Range(0.5, 1.0))
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Truth JSON to write")->required();
}

}  // namespace armature::cli
