// `armature convert IN OUT`: trajectories from any format read_trajectories reads (CSV, a
// Hopkins 155 .mat, - for standard input) to the CSV every command reads; `--labels` also writes
// a Hopkins sequence's motion groups as the truth `score` takes.
#include "commands.h"

#include "armature/eval/hopkins.h"
#include "armature/json.h"
#include "armature/trajectories_io.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace armature::cli {
namespace {

struct ConvertArgs {
  std::string input, output, labels;
};

bool is_mat(const std::string& path) { return std::filesystem::path(path).extension() == ".mat"; }

void run_convert(const ConvertArgs& args) {
  const std::string ext = std::filesystem::path(args.output).extension().string();
  if (args.output != "-" && ext != ".csv") {
    throw Error(args.output + ": trajectories are written as CSV (OUT ends in .csv, or is - for standard output)");
  }
  if (!args.labels.empty() && !is_mat(args.input)) {
    throw Error("--labels: " + args.input + " has no labels; only a Hopkins 155 .mat carries them");
  }
  // Everything is read (and checked) before anything is written; a .mat whose labels are
  // wanted is read once for both.
  std::optional<HopkinsMat> mat;
  if (!args.labels.empty()) mat = read_hopkins_mat(args.input);
  const Trajectories tracks = mat ? mat->tracks : read_trajectories(args.input);
  std::string labels;
  if (mat) {
    const synth::Truth truth = eval::hopkins_truth(*mat, std::filesystem::path(args.input).stem().string());
    Json j;
    j["scene"] = truth.scene;
    j["frames"] = truth.frames;
    j["points"] = Json::array();
    for (const synth::TruthPoint& p : truth.points) j["points"].push_back({{"id", p.id}, {"part", p.part}});
    labels = j.dump(1) + "\n";
  }
  write_trajectories_csv(tracks, args.output);
  std::ostream& say = summary_stream(args.output == "-" ? args.output : args.labels);
  say << args.input << ": " << tracks.num_points() << " points, " << tracks.num_frames << " frames -> wrote "
      << args.output << "\n";
  if (!labels.empty()) {
    write_text_file_atomic(args.labels, labels);
    say << "wrote " << args.labels << " (the motion groups as truth: points[{id, part}])\n";
  }
}

}  // namespace

void add_convert_command(CLI::App& app) {
  const auto [cmd, args] = add_command<ConvertArgs>(
      app, "convert",
      "Convert trajectories to the CSV every command reads (frame,point,x,y): from a CSV (which it "
      "checks and rewrites), a Hopkins 155 .mat, or - (standard input)",
      run_convert);
  cmd->add_option("input", args->input, "Trajectories: a CSV, a Hopkins 155 .mat, or - for standard input")->required();
  cmd->add_option("output", args->output, "CSV to write (nothing is written on error; - writes standard output)")
      ->required();
  cmd->add_option("--labels", args->labels,
                  "From a Hopkins .mat: also write its motion groups as truth JSON (points[{id, part}]) for score");
}

}  // namespace armature::cli
