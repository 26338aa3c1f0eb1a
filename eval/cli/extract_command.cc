// `armature extract TRACKS.csv -o MODEL.json`: the paper's pipeline on one trajectory file.
#include "commands.h"
#include "settings_flags.h"

#include "armature/eval/sweep.h"
#include "armature/extract.h"
#include "armature/model_json.h"
#include "armature/trajectories_io.h"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct ExtractArgs {
  std::string tracks, model;
  bool no_timings = false;
  std::string method = "armature";
  int groups = 0;
  uint64_t seed = 1;
  ExtractOptions options;
};

void run_extract(const ExtractArgs& args) {
  const ExtractOptions& options = args.options;
  if (args.method == "ssc" && args.groups < 1) {
    throw Error("--method ssc needs --groups K, the number of groups (it cannot find it)");
  }
  if (args.method.rfind("baseline-", 0) == 0 && args.groups != 0) {
    throw Error("--groups: --method " + args.method + " is the paper's baseline and cannot be told the number of parts");
  }
  Trajectories tracks = read_trajectories(args.tracks, options.num_threads);
  // The method's kind as sweep configs name it; its settings are the flags' (from the default,
  // or the paper's with --paper), the threshold baseline's with the threshold criterion.
  const eval::MethodSpec method = eval::method_of_kind(args.method == "armature" ? "extract" : args.method, "--method");
  ExtractOptions settings = options;
  eval::apply_method_kind(args.method, &settings);
  const Model model = method.kind == eval::MethodKind::kExtract
                          ? extract(std::move(tracks), settings, args.groups)  // spares a copy of dense tracks
                          : eval::method_model(method, tracks, args.groups, args.seed, settings);
  write_model_json(model, args.model, !args.no_timings);

  std::ostream& say = summary_stream(args.model);
  say << args.tracks << ": " << model.num_points << " points, " << model.frames
            << " frames -> " << model.num_objects << " object(s), " << model.parts.size()
            << " part(s), " << model.joints.size() << " joint(s), "
            << model.unassigned.size() << " unassigned point(s)\n";
  if (!model.incomplete.empty()) {
    size_t assigned = 0;
    for (const ModelPart& p : model.parts) {
      for (int id : p.points) assigned += std::binary_search(model.incomplete.begin(), model.incomplete.end(), id);
    }
    say << "  " << model.incomplete.size() << " of " << model.num_points << " tracks miss some frame: ";
    if (model.block.empty()) {
      say << "parts and joints are found from the others";
    } else {
      say << "parts and joints are found from the tracks seen in every frame " << model.block[0] << ".."
          << model.block[1] << ", and the parts' frames carried beyond by the tracks they took";
    }
    if (options.motion.enabled) {
      say << ", then " << assigned << " of them went to the part whose motion they follow";
    } else {
      say << " (as the paper; they are left out)";
    }
    say << "\n";
  }
  for (const ModelJoint& j : model.joints) {
    const int first = j.seen.empty() ? 0 : j.seen[0][0];  // the first frame it is seen in
    say << "  joint " << j.parts[0] << "-" << j.parts[1] << ": mu = " << std::setprecision(3)
              << j.inaccuracy << " px, at frame " << first << " (" << std::fixed << std::setprecision(1)
              << j.track[first].x() << ", " << j.track[first].y() << ")\n"
              << std::defaultfloat;
  }
  say << "  tree:";
  for (const auto& [parent, child] : model.tree) say << " " << parent << "->" << child;
  say << (model.tree.empty() ? " (no joints)" : "") << "\n";
  say << "wrote " << args.model << "\n";
  if (model.parts.empty()) {
    std::cerr << "armature: note: no part found: either every triangle has an edge whose length "
                 "varies by "
              << model.relevance_threshold
              << " px or more (the threshold used; noisy tracks need a larger --eps-r), or every "
                 "group of relevant "
                 "triangles is smaller than --min-triangles = "
              << options.parts.min_triangles << "\n";
  }
}

}  // namespace

void add_extract_command(CLI::App& app) {
  const auto [cmd, args] = add_command<ExtractArgs>(
      app, "extract", "Find rigid parts, joints and the kinematic tree in a trajectories CSV and "
                      "write the model JSON. Thresholds default to the paper's (Table 1, synthetic "
                      "sequence); grouping defaults to the part-signal criterion, which measured "
                      "better (--paper for the paper's).",
                      run_extract);
  cmd->add_option("tracks", args->tracks, "Trajectories: a CSV (header frame,point,x,y; pixels; - reads standard input) or a Hopkins 155 .mat")
      ->required();
  cmd->add_option("-o,--output", args->model, "Model JSON to write (nothing is written on error; - writes standard output)")
      ->required();
  // Before the settings, so that they refine the paper's method (flags apply in this order).
  std::string paper;
  const Json paper_settings = settings_to_json(extract_settings(), ExtractOptions::paper());
  for (const auto& [key, value] : paper_settings.items()) {
    paper += (paper.empty() ? "" : ", ") + key + " " + default_text(value);
  }
  cmd->add_flag_function(
      "--paper", [o = &args->options](std::int64_t) { *o = ExtractOptions::paper(); },
      "Start from exactly the paper's method (" + paper + "); settings given beside it change it");
  add_setting_flags(cmd, extract_settings(), &args->options);
  cmd->add_option("--method", args->method,
                  "armature (this method, as the settings make it), ssc (Sparse Subspace "
                  "Clustering, Elhamifar & Vidal 2013, told --groups) or ransac (sequential RANSAC "
                  "of planar rigid motions); the peers' groups get joints "
                  "from the same joint stages; or the paper's Fig. 4 baselines, with --paper: "
                  "baseline-threshold (the settings given, with --criterion threshold) or "
                  "baseline-triangles (the settings' parts; joints where a triangle has two rigid "
                  "edges and one that is not)")
      ->check(CLI::IsMember({"armature", "ssc", "ransac", "baseline-threshold", "baseline-triangles"}))
      ->capture_default_str();
  cmd->add_option("--groups", args->groups,
                  "The number of rigid parts, when known (needed by ssc; armature and ransac find it "
                  "when not told)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", args->seed, "Seed of ssc's k-means and of ransac's draws")->capture_default_str();
  cmd->add_flag("--no-timings", args->no_timings,
                "Leave the per-stage timings out of the model, so reruns are byte-identical");
}

}  // namespace armature::cli
