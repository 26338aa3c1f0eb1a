// Scoring a model against the ground truth of a synthesised sequence, or against any truth
// that gives point labels (a user's, a Hopkins sequence's): joints and the tree are scored only
// when the truth gives joints (Truth::joints_given; else their rates are NaN).
//
// Grouping. Each scored point has a true class (its part; outliers and sliding points form the
// class "no part", whose right answer is to be unassigned) and a found label (its model part,
// or unassigned).
//   misclassification = 1 − (Σ over the best one-to-one matching of found parts to true parts of
//       the points they share + unlabelled points left unassigned) / points scored;
//     the matching maximises the shared points (Hungarian, over each true part's best candidates), and every
//     other point counts as misclassified, unassigned ones included;
//   adjusted Rand index between true classes and found labels (unassigned points form one
//     cluster, as do unlabelled ones);
//   over-segmented true parts: those with ≥ 2 found parts each holding ≥ 20 % of its points;
//   under-segmented found parts: those with ≥ 2 true parts each making ≥ 20 % of its points.
// Joints. A found part stands for the true part most of its points belong to. A found joint
// matches a true joint when its two parts stand for the true joint's two parts; of several, the
// one of least error is the match. recall = matched true joints / true joints, precision =
// matches / found joints. A matched joint's error is the mean over frames of the distance
// between its track and the true one (px); the relative error divides that by the mean length
// of the two links it joins.
// Tree. Found tree edges, mapped like joints, against the true parent–child edges (undirected).
#pragma once

#include "armature/extract.h"
#include "armature/settings.h"
#include "armature/synth/truth.h"

#include <nlohmann/json.hpp>

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace armature::eval {

struct ScoreOptions {
  bool background = true;   // score the background's points (false: leave them out)
  bool unlabelled = true;   // score outliers and sliding points (false: leave them out)
};
// background, unlabelled: the flags of `armature score`.
const SettingsTable<ScoreOptions>& score_settings();

struct GroupingMetrics {
  int points = 0;                   // points scored
  double misclassification = 0;     // fraction of points scored
  double unassigned = 0;            // fraction of points scored left without a part
  double split = 0, mixed = 0;      // fractions misclassified in split-off or mixed parts (LabelAgreement)
  double ari = 0;                   // adjusted Rand index
  int parts_found = 0, parts_true = 0;
  int over_segmented = 0, under_segmented = 0;
};

// A true joint and the found joint matched to it (found −1 and error NaN when none was).
struct JointMatch {
  std::array<int, 2> true_parts{}, found_parts{-1, -1};  // the truth's part ids, the model's
  int found = -1;                                        // index into the model's joints
  double error = std::numeric_limits<double>::quiet_NaN();  // px, as error_mean's terms
};

struct JointMetrics {
  int true_joints = 0, found_joints = 0, matched = 0;
  std::vector<JointMatch> matches;  // one per true joint, in the truth's order
  double recall = 0, precision = 0;
  // Over matched joints; NaN when none matched.
  double error_mean = 0, error_median = 0, error_max = 0;  // px
  double relative_error_mean = 0;                          // fraction of the links' length
  // error_mean over the oracle's on the same data (set by sweeps that run the oracle), else NaN.
  double error_vs_oracle = std::numeric_limits<double>::quiet_NaN();
};

struct TreeMetrics {
  int true_edges = 0, found_edges = 0, matched = 0;
  double precision = 0, recall = 0;
};

struct Metrics {
  GroupingMetrics grouping;
  JointMetrics joints;
  TreeMetrics tree;
};

// Throws Error when model and truth are not of the same sequence (frames, points).
Metrics score(const synth::Truth& truth, const Model& model, const ScoreOptions& options = {});

nlohmann::ordered_json metrics_to_json(const Metrics& m);

// Every metric described once: the sweep's CSV columns, the gate's directions and the report's
// tables and plots (which read metric_table_to_json() from the file the sweep writes) all come
// from this table.
enum class Better { kLower, kHigher, kNeither };  // kNeither: a count, no better or worse
struct MetricSpec {
  std::string name;   // "group.metric", e.g. "joints.error_mean"
  std::string unit;   // "fraction", "px", "count", "" (a ratio or index)
  Better better;
  std::string label;  // for tables and plots, e.g. "joint error"
  bool summary;       // in the sweep report's tables and plots
  double (*get)(const Metrics&);
  bool count() const { return unit == "count"; }
};
const std::vector<MetricSpec>& metric_table();
// The spec of `name`, or nullptr.
const MetricSpec* find_metric(const std::string& name);
// [{name, unit, better: "lower"|"higher"|"neither", label, summary}, ...] in table order.
nlohmann::ordered_json metric_table_to_json();

// Flat "group.metric" names and values, in table order (the sweep's CSV columns); NaN where a
// metric is undefined (no joint matched, no joint found).
struct MetricField {
  const MetricSpec* spec;
  double value;
};
std::vector<MetricField> flatten(const Metrics& m);
// The metrics as text: a line per group of metric_table(), each value in its unit ("none" where
// undefined).
std::string brief_report(const Metrics& m);

// Misclassification and ARI of found labels (−1: unassigned) against true labels (−1: "no
// class", right when unassigned), one entry per point. Where the misclassified points are, as
// fractions of all: unassigned (found −1; those of no class among them are right), in a found
// part that the matching pairs with no class (`split`: a class in several parts keeps one), or
// in a part paired with another class than theirs (`mixed`: classes in one part, or points of
// no class in a part), so that misclassification = unassigned − (no class and unassigned) +
// split + mixed.
struct LabelAgreement {
  double misclassification = 0, unassigned = 0, ari = 0;
  double split = 0, mixed = 0;
};
// Work and memory grow with the points and with k² · c for k labels on the smaller side and
// c ≤ k² candidates on the other; k above kMaxMatchedGroups is refused (Error).
constexpr int kMaxMatchedGroups = 200;
LabelAgreement compare_labels(const std::vector<int>& truth, const std::vector<int>& found);

}  // namespace armature::eval
