// Accuracy sweeps: scenes × noise levels × seeds × methods, each run scored against its truth.
//
// Config (JSON):
//   {"name": "noise", "frames": 200, "seeds": [1, 2, 3],
//    "scenes": [{"scene": "chain", "params": {"links": 3}}, {"scene": "human"}],
//    "grids": [{"sigma": [0, 1, 2, 4, 8], "elastic": [1]}, {"sigma": [0.5], "elastic": [0, 2, 8]}],
//    "methods": {"paper": {"paper": true}, "robust": {"criterion": "part-signal", "alpha": 2}}}
// Each grid is the product of its axes; the points are the union of the grids' points, in order,
// without repeats. Axes are synth's settings frames, sigma, elastic, outliers, sliding, density,
// spacing, amplitude, dropout and life, and tracker: "synth" (the simulator's tracks, the default) or
// "klt" (the scene rendered as a video, render.h, tracked with KLT, track.h, each track's truth
// from the label maps) (an axis left out is the config's frames, 0 for the six noise axes,
// synth's default for the others), and any method setting below, which then applies to every
// extracting method on top of its own settings. Method settings: paper (true: start from
// ExtractOptions::paper(), whatever its place), then any key of extract_settings() that changes
// results (the flags of `armature extract` without dashes: eps_r, adaptive_eps_r, criterion,
// alpha, threshold, min_triangles, motion_groups, …, tree_joints). Unknown keys are errors.
// {"method": "oracle"} is the oracle (oracle.h), with no other key; when a config has one, every
// method's joints.error_vs_oracle is its joint error over the oracle's on the same run.
// {"method": "ssc"} is Sparse Subspace Clustering (armature/ssc.h) told the truth's number of parts,
// seeded with the run's seed; its other settings are the joint stages' (model_of_partition).
// {"method": "ransac"} is sequential RANSAC (armature/ransac.h), likewise told and seeded.
// "told": true gives an extracting method the truth's number of parts (extract's `groups`; it
// needs motion_groups), "told": false lets ransac find it; ssc is always told.
// {"method": "baseline-threshold"} is the paper's first baseline (Fig. 4): the paper's settings
// with the pyramid's criterion "threshold" (a global threshold, the setting threshold, 0.25 rad),
// and whatever other settings the method gives. {"method": "baseline-triangles"} is the second
// (baseline_triangles in armature/extract.h): the paper's parts, and joints where a triangle has
// two rigid edges and one that is not; other settings likewise.
// {"method": "command", "command": ["python3", "mine.py", "{tracks}", "{model}"]} is the user's
// own method: a program run with that argument vector (no shell), where {tracks} becomes the path
// of the run's trajectories CSV, {model} the path its model JSON must be written to and {groups}
// the truth's number of parts, within any argument; it must exit 0 and write a valid model,
// else the run fails with the reason (its exit status and the end of what it printed, or the
// model's first error). {tracks} and {model} are required; no other key is allowed.
//
// A run is one (scene, noise point, seed): its data are synthesised once and extracted with
// every method. Run indices follow the order scenes × noise points × seeds.
#pragma once

#include "armature/eval/score.h"
#include "armature/extract.h"
#include "armature/synth/generate.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace armature::eval {

struct SceneEntry {
  std::string scene;
  std::map<std::string, double> params;
  std::string label() const;  // "chain" or "chain(links=5)"
};

// A point of the grids: the data's settings that the sweep varies (synth's settings of the
// names synth_axes() lists, in `data`; scene, parameters and seed are the run's), and the method
// settings it varies.
struct NoisePoint {
  synth::SynthOptions data;
  std::string tracker = "synth";  // synth: the simulator's tracks; klt: KLT tracks of the rendered video
  nlohmann::ordered_json settings = nlohmann::ordered_json::object();  // method settings, by key
};

// The data axes, in the CSV's order: synth's settings (by their keys), then tracker.
const std::vector<std::string>& synth_axes();

// What a method is: the extraction with its settings, the oracle (oracle.h), which reads the
// truth and takes no settings, SSC told the number of parts, or a program (the user's method).
enum class MethodKind { kExtract, kOracle, kSsc, kRansac, kCommand, kBaselineTriangles };

struct MethodSpec {
  std::string name;
  MethodKind kind = MethodKind::kExtract;
  ExtractOptions options;  // kExtract, and kSsc's joint stages
  std::vector<std::string> command;  // kCommand: the argument vector, placeholders unreplaced
  bool told = false;  // given the truth's number of parts (kExtract, kRansac; kSsc always)
};

// The method of a sweep config's "method" (`kind`: extract, oracle, ssc, ransac, command,
// baseline-threshold or baseline-triangles) before its settings: the baselines start from the
// paper's settings (baseline-threshold with the threshold criterion), ssc and ransac are told.
// Throws Error naming `where` for another kind.
MethodSpec method_of_kind(const std::string& kind, const std::string& where);
// What a method of that kind changes in the settings it is given: baseline-threshold is them with
// the threshold criterion; every other kind takes them as they are. method_of_kind applies it to
// the paper's settings, `armature extract --method` to its flags'.
void apply_method_kind(const std::string& kind, ExtractOptions* options);
// The model of `tracks` by `m` with `options` (m's own, or as a run varies them), told `groups`
// (> 0) or not; `seed` seeds the peers. Every kind but the oracle and command methods, which
// need a run's truth and files (throws Error).
Model method_model(const MethodSpec& m, const Trajectories& tracks, int groups, uint64_t seed,
                   const ExtractOptions& options);
// The model of `tracks` by a command method: its program run on them, {groups} replaced by
// `groups`, in a temporary directory of its own (named by the process, `tag` and m's name) that
// is removed after; throws Error with the reason when it fails (see the config's "command").
Model command_model(const MethodSpec& m, const Trajectories& tracks, int groups, const std::string& tag);
// A method of a sweep config, `settings` being its value under "methods" (a method's settings, or
// {"method": KIND, ...}); throws Error naming `where`.
MethodSpec parse_method(const std::string& name, const nlohmann::ordered_json& settings, const std::string& where);
// A method from the command line, NAME=JSON (`--method`), JSON as parse_method takes it; NAME is
// a CSV field and a table's column, so without commas, quotes, |, `, / or line breaks. Throws
// Error naming "--method NAME".
MethodSpec parse_method_flag(const std::string& text);

struct SweepConfig {
  std::string name = "sweep";
  int frames = 200;
  std::vector<uint64_t> seeds;
  std::vector<SceneEntry> scenes;
  std::vector<NoisePoint> noise;
  std::vector<MethodSpec> methods;
};

// The most runs (scenes × points × seeds) one grid of a sweep may ask for.
constexpr double kMaxSweepExtractions = 1e6;

// Throws Error naming `source` and the key.
SweepConfig parse_sweep_config(const nlohmann::ordered_json& j, const std::string& source);
SweepConfig read_sweep_config(const std::string& path);

// Applies method settings (the keys above) to `options`; throws Error on an unknown key or a
// bad value, naming `where`.
void apply_method_settings(const nlohmann::ordered_json& settings, const std::string& where,
                           ExtractOptions* options);
// One method setting from text (as on the command line: --set eps_r=10).
void apply_method_setting_text(const std::string& key, const std::string& text, const std::string& where,
                               ExtractOptions* options);

struct Run {
  int index = 0;
  int scene = 0;  // index into SweepConfig::scenes
  NoisePoint noise;
  uint64_t seed = 0;
};

std::vector<Run> plan_runs(const SweepConfig& config);

struct RunResult {
  Run run;
  std::string method;
  Metrics metrics;
  StageTimings timings;
  double synth_seconds = 0;
  std::string error;  // non-empty when extraction failed on this run's data
};

// The options an extracting method runs `run` with: its own, then the run's method axes, on one
// thread (runs, not stages, share the cores).
ExtractOptions method_options(const MethodSpec& method, const Run& run);

// Synthesises the run's data and extracts and scores it with every method (one result each).
std::vector<RunResult> execute_run(const SweepConfig& config, const Run& run);

// Executes `runs` on `jobs` threads; `done` is called once per run, never concurrently. Results
// do not depend on `jobs`.
void execute_runs(const SweepConfig& config, const std::vector<Run>& runs, int jobs,
                  const std::function<void(const std::vector<RunResult>&)>& done);

// CSV: one row per (run, method); every parameter, every metric, and the timings.
std::string csv_header();
std::string csv_row(const SweepConfig& config, const RunResult& result);
// The columns that identify a row: "run" and "method".
std::string row_key(int run, const std::string& method);
// The row's first columns: its key, the scene and the noise; a resumed CSV must agree on them.
std::string csv_run_prefix(const SweepConfig& config, const Run& run, const std::string& method);

}  // namespace armature::eval
