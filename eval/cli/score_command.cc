// `armature score TRUTH.json MODEL.json`: grouping, joint and tree metrics.
#include "commands.h"
#include "settings_flags.h"

#include "armature/eval/hopkins.h"
#include "armature/eval/score.h"
#include "armature/model_json.h"

#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct ScoreArgs {
  std::string truth, model;
  bool text = false;
  eval::ScoreOptions options;
};

void run_score(const ScoreArgs& args) {
  const synth::Truth truth = eval::read_truth(args.truth);
  const Model model = read_model_json(args.model);
  const eval::ScoreOptions& options = args.options;
  const eval::Metrics metrics = [&] {
    try {
      return eval::score(truth, model, options);
    } catch (const Error& e) {
      throw Error(args.truth + " vs " + args.model + ": " + e.what());
    }
  }();
  if (args.text) {
    std::cout << eval::brief_report(metrics);
  } else {
    std::cout << eval::metrics_to_json(metrics).dump(1) << "\n";
  }
}

}  // namespace

void add_score_command(CLI::App& app) {
  const auto [cmd, args] = add_command<ScoreArgs>(
      app, "score", "Score a model against the truth of a synthesised sequence: grouping "
                    "(misclassification after the best one-to-one matching, unassigned, ARI), "
                    "joints (recall, precision, localisation error in px and in link lengths), tree "
                    "edges",
                    run_score);
  cmd->add_option("truth", args->truth, "Truth JSON: armature synth's, or your own (points[{id, part}] at least; README \"Files\"), or a Hopkins 155 .mat (its motion groups)")
      ->required();
  cmd->add_option("model", args->model, "Model JSON from armature extract (- reads standard input)")->required();
  cmd->add_flag("--text", args->text, "A readable summary instead of JSON");
  add_setting_flags(cmd, eval::score_settings(), &args->options);
}

}  // namespace armature::cli
