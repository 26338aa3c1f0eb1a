// `armature score TRUTH.json MODEL.json`: grouping, joint and tree metrics.
#include "commands.h"

#include "armature/eval/hopkins.h"
#include "armature/eval/score.h"
#include "armature/model_json.h"

#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct ScoreArgs {
  std::string truth, model;
  bool text = false, no_background = false, no_unlabelled = false;
};

void run_score(const ScoreArgs& args) {
  const synth::Truth truth = eval::read_truth(args.truth);
  const Model model = read_model_json(args.model);
  eval::ScoreOptions options;
  options.background = !args.no_background;
  options.unlabelled = !args.no_unlabelled;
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
                   "(misclassification after the best one-to-one matching, unassigned, ARI), joints "
                   "(recall, precision, localisation error in px and in link lengths), tree edges", run_score);
  cmd->add_option("truth", args->truth, "Truth JSON from armature synth, or a Hopkins 155 .mat (its motion groups)")
      ->required();
  cmd->add_option("model", args->model, "Model JSON from armature extract")->required();
  cmd->add_flag("--text", args->text, "A readable summary instead of JSON");
  cmd->add_flag("--no-background", args->no_background, "Leave the background's points out of grouping scores");
  cmd->add_flag("--no-unlabelled", args->no_unlabelled,
                "Leave outliers and sliding points out of grouping scores");
}

}  // namespace armature::cli
