// `armature extract TRACKS.csv -o MODEL.json`: the paper's pipeline on one trajectory file.
#include "commands.h"

#include "armature/extract.h"
#include "armature/io.h"

#include <iomanip>
#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct ExtractArgs {
  std::string tracks, model;
  std::string criterion = to_string(ExtractOptions{}.pyramid.criterion);
  bool paper = false;
  bool no_timings = false;
  ExtractOptions options;
};

void run_extract(const ExtractArgs& args) {
  ExtractOptions options = args.paper ? ExtractOptions::paper() : args.options;
  options.num_threads = args.options.num_threads;
  if (!args.paper) options.pyramid.criterion = parse_merge_criterion(args.criterion);
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
  const Trajectories tracks = read_trajectories_csv(args.tracks);
  const Model model = extract(tracks, options);
  write_model_json(model, args.model, !args.no_timings);

  std::cout << args.tracks << ": " << model.num_points << " points, " << model.frames
            << " frames -> " << model.num_objects << " object(s), " << model.parts.size()
            << " part(s), " << model.joints.size() << " joint(s), "
            << model.unassigned.size() << " unassigned point(s)\n";
  for (const ModelJoint& j : model.joints) {
    std::cout << "  joint " << j.parts[0] << "-" << j.parts[1] << ": mu = " << std::setprecision(3)
              << j.inaccuracy << " px, at frame 0 (" << std::fixed << std::setprecision(1)
              << j.track[0].x() << ", " << j.track[0].y() << ")\n"
              << std::defaultfloat;
  }
  std::cout << "  tree:";
  for (const auto& [parent, child] : model.tree) std::cout << " " << parent << "->" << child;
  std::cout << (model.tree.empty() ? " (no joints)" : "") << "\n";
  std::cout << "wrote " << args.model << "\n";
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
  auto args = std::make_shared<ExtractArgs>();
  ExtractOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "extract",
      "Find rigid parts, joints and the kinematic tree in a trajectories CSV and write the model "
      "JSON. Thresholds default to the paper's (Table 1, synthetic sequence); grouping defaults "
      "to the part-signal criterion, which measured better (--paper for the paper's).");
  cmd->add_option("tracks", args->tracks, "Trajectories CSV: header frame,point,x,y; pixels")
      ->required();
  cmd->add_option("-o,--output", args->model, "Model JSON to write (nothing is written on error)")
      ->required();
  auto* paper = cmd->add_flag("--paper", args->paper,
                              "Use exactly the paper's method and settings (eps_r 15 px, eps_a "
                              "0.4 rad, eps_v 20 px, 20 windows, MST contrast pyramid with alpha "
                              "1, every part kept)");
  const std::vector<CLI::Option*> method = {
      cmd->add_option("--eps-r", o.filter.max_length_variation,
                      "eps_r, px: a triangle is relevant iff each edge's length varies by less")
          ->capture_default_str(),
      cmd->add_flag("--adaptive-eps-r,!--fixed-eps-r", o.filter.adaptive,
                    "Raise eps_r above its value when the tracks' length noise needs it "
                    "(default; --fixed-eps-r keeps eps_r as given, as the paper does)"),
      cmd->add_option("--criterion", args->criterion,
                      "Pyramid merge criterion: mst (edge weight = least triangle dissimilarity "
                      "between two parts) or part-signal (max_t |O_P1 - O_P2| of part signals)")
          ->capture_default_str(),
      cmd->add_option("--alpha", o.pyramid.alpha,
                      "alpha, rad x triangles: contrast term of the merge test "
                      "w <= min(Int(C) + alpha/|C|) over both parts")
          ->capture_default_str(),
      cmd->add_option("--min-triangles", o.parts.min_triangles,
                      "Least triangles of a part; smaller groups are dropped (paper: 1)")
          ->capture_default_str(),
      cmd->add_option("--eps-a", o.hypotheses.min_rotation,
                      "eps_a, rad: least relative rotation of two parts between t1 and t2 for "
                      "a joint hypothesis, in (0, pi)")
          ->capture_default_str(),
      cmd->add_option("--windows", o.hypotheses.num_windows,
                      "W: equal time windows; their W+1 boundaries are the instants t1 < t2")
          ->capture_default_str(),
      cmd->add_option("--eps-v", o.verify.max_inaccuracy,
                      "eps_v, px: a joint is valid iff its two part-frame positions stay closer "
                      "than this in every frame")
          ->capture_default_str(),
  };
  for (CLI::Option* opt : method) paper->excludes(opt);
  cmd->add_option("--threads", args->options.num_threads,
                  "Worker threads (0: every core); the model does not depend on it")
      ->capture_default_str();
  cmd->add_flag("--no-timings", args->no_timings,
                "Leave the per-stage timings out of the model, so reruns are byte-identical");
  cmd->callback([args] { run_extract(*args); });
}

}  // namespace armature::cli
