// Grouping, joint and tree metrics.
#include "armature/eval/score.h"

#include "armature/disjoint_sets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace armature::eval {
namespace {

constexpr double kSegmentShare = 0.2;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Dense ids 0..k−1 for the values ≥ 0 of `labels`, in ascending order.
std::map<int, int> dense(const std::vector<int>& labels) {
  std::map<int, int> out;
  for (int l : labels) {
    if (l >= 0) out.emplace(l, 0);
  }
  int k = 0;
  for (auto& [label, id] : out) id = k++;
  return out;
}

double choose2(double n) { return n * (n - 1) / 2; }

// The one-to-one assignment of every row to a distinct column of `gain` (rows ≤ columns) of the
// greatest total gain, as each row's column: the Hungarian method with potentials on the
// rectangular matrix, O(rows² · columns).
std::vector<int> max_gain_assignment(const std::vector<std::vector<long>>& gain) {
  const int n = static_cast<int>(gain.size()), m = static_cast<int>(gain[0].size());
  constexpr long kInf = std::numeric_limits<long>::max() / 4;
  // Minimising cost = −gain; rows and columns 1-based, column 0 the free row's start.
  std::vector<long> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> row_of(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<long> least(m + 1, kInf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = row_of[j0];
      long delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const long cur = -gain[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < least[j]) {
          least[j] = cur;
          way[j] = j0;
        }
        if (least[j] < delta) {
          delta = least[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          least[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column_of(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (row_of[j] != 0) column_of[row_of[j] - 1] = j - 1;
  }
  return column_of;
}

}  // namespace

LabelAgreement compare_labels(const std::vector<int>& truth, const std::vector<int>& found) {
  LabelAgreement out;
  const size_t n = truth.size();
  if (n == 0) return out;
  const std::map<int, int> t_ids = dense(truth), f_ids = dense(found);
  // The contingency table, sparse (only classes and parts that share points have a cell), with
  // one extra row/column for −1: its size is bounded by the points, whatever the labels.
  const int rows = static_cast<int>(t_ids.size()) + 1, cols = static_cast<int>(f_ids.size()) + 1;
  std::map<std::pair<int, int>, long> table;
  size_t unassigned = 0, unlabelled_left_alone = 0;
  for (size_t i = 0; i < n; ++i) {
    const int r = truth[i] < 0 ? rows - 1 : t_ids.at(truth[i]);
    const int c = found[i] < 0 ? cols - 1 : f_ids.at(found[i]);
    ++table[{r, c}];
    unassigned += found[i] < 0;
    unlabelled_left_alone += truth[i] < 0 && found[i] < 0;
  }
  // Best one-to-one matching of true classes to found parts by shared points. An optimal
  // matching pairs each element of the smaller side with one of its k best partners (k the
  // smaller side's size: of those, at most k − 1 can be taken by the others), so only those
  // candidates enter the assignment, at most k² of them; k itself is capped.
  const int small = std::min(rows, cols) - 1;
  if (small > kMaxMatchedGroups) {
    throw Error("score: " + std::to_string(rows - 1) + " true parts and " + std::to_string(cols - 1) +
                " found parts; matching is limited to " + std::to_string(kMaxMatchedGroups) +
                " on the smaller side");
  }
  long matched = 0;
  std::vector<int> class_of_part(cols - 1, -1);  // the true class each found part is matched to
  if (small > 0) {
    const bool by_row = rows <= cols;  // the smaller side indexes the candidates' owners
    std::vector<std::vector<std::pair<long, int>>> best(small);  // (count, partner)
    for (const auto& [rc, count] : table) {
      const auto [r, c] = rc;
      if (r == rows - 1 || c == cols - 1) continue;
      best[by_row ? r : c].push_back({count, by_row ? c : r});
    }
    std::map<int, int> partner_index;  // candidate partner -> column of the assignment
    for (auto& b : best) {
      std::sort(b.begin(), b.end(), [](const auto& x, const auto& y) {
        return x.first != y.first ? x.first > y.first : x.second < y.second;
      });
      if (static_cast<int>(b.size()) > small) b.resize(small);
      for (const auto& [count, partner] : b) partner_index.emplace(partner, 0);
    }
    int k = 0;
    std::vector<int> partner_at;  // column of the assignment -> candidate partner
    for (auto& [partner, index] : partner_index) {
      index = k++;
      partner_at.push_back(partner);
    }
    std::vector<std::vector<long>> gain(small, std::vector<long>(std::max(k, small), 0));  // rows ≤ columns
    for (int owner = 0; owner < small; ++owner) {
      for (const auto& [count, partner] : best[owner]) gain[owner][partner_index[partner]] = count;
    }
    const std::vector<int> column_of = max_gain_assignment(gain);
    for (int owner = 0; owner < small; ++owner) {
      const int column = column_of[owner];
      if (column >= k || gain[owner][column] == 0) continue;  // paired with no part sharing a point
      matched += gain[owner][column];
      const int partner = partner_at[column];
      class_of_part[by_row ? partner : owner] = by_row ? owner : partner;
    }
  }
  out.misclassification = 1.0 - static_cast<double>(matched + unlabelled_left_alone) / n;
  out.unassigned = static_cast<double>(unassigned) / n;
  size_t split = 0, mixed = 0;
  for (const auto& [rc, count] : table) {
    const auto [r, c] = rc;
    if (c == cols - 1) continue;
    if (class_of_part[c] < 0) {
      split += count;
    } else if (class_of_part[c] != r || r == rows - 1) {
      mixed += count;
    }
  }
  out.split = static_cast<double>(split) / n;
  out.mixed = static_cast<double>(mixed) / n;

  // Adjusted Rand index (Hubert & Arabie).
  double index = 0, a = 0, b = 0;
  std::vector<double> row_sum(rows, 0), col_sum(cols, 0);
  for (const auto& [rc, count] : table) {
    index += choose2(static_cast<double>(count));
    row_sum[rc.first] += count;
    col_sum[rc.second] += count;
  }
  for (double v : row_sum) a += choose2(v);
  for (double v : col_sum) b += choose2(v);
  const double expected = a * b / choose2(static_cast<double>(n));
  const double max_index = 0.5 * (a + b);
  out.ari = max_index == expected ? 1.0 : (index - expected) / (max_index - expected);
  return out;
}

namespace {

// Point id → label maps of the found parts and the true parts (−1 for outliers and sliding
// points), after checking that model and truth are of the same sequence.
struct PointLabels {
  std::map<int, int> found, truth;
};

PointLabels point_labels(const synth::Truth& truth, const Model& model) {
  if (truth.frames != 0 && model.frames != truth.frames) {  // 0: the truth does not say
    throw Error("score: the model has " + std::to_string(model.frames) + " frames, the truth " +
                std::to_string(truth.frames));
  }
  if (model.num_points != static_cast<int>(truth.points.size())) {
    throw Error("score: the model has " + std::to_string(model.num_points) + " points, the truth " +
                std::to_string(truth.points.size()));
  }
  PointLabels l;
  for (const ModelPart& p : model.parts) {
    for (int id : p.points) l.found[id] = p.id;
  }
  for (const synth::TruthPoint& p : truth.points) l.truth[p.id] = p.part;
  for (const auto& [id, part] : l.found) {
    if (!l.truth.count(id)) throw Error("score: model point " + std::to_string(id) + " is not in the truth");
  }
  return l;
}

// The grouping metrics over the points scored, and the true part each found part stands for
// (the one most of its points belong to; −1 for a part with none).
GroupingMetrics grouping_metrics(const synth::Truth& truth, const Model& model, const PointLabels& labels,
                                 const ScoreOptions& options, std::vector<int>* stands_for) {
  std::vector<int> t_labels, f_labels;
  for (const synth::TruthPoint& p : truth.points) {
    const bool background = p.part >= 0 && truth.parts[p.part].background;
    if ((background && !options.background) || (p.part < 0 && !options.unlabelled)) continue;
    t_labels.push_back(p.part);
    const auto it = labels.found.find(p.id);
    f_labels.push_back(it == labels.found.end() ? -1 : it->second);
  }
  GroupingMetrics g;
  g.points = static_cast<int>(t_labels.size());
  const LabelAgreement agreement = compare_labels(t_labels, f_labels);
  g.misclassification = agreement.misclassification;
  g.unassigned = agreement.unassigned;
  g.split = agreement.split;
  g.mixed = agreement.mixed;
  g.ari = agreement.ari;
  g.parts_found = static_cast<int>(model.parts.size());
  for (const synth::TruthPart& p : truth.parts) g.parts_true += options.background || !p.background;
  std::map<int, std::map<int, int>> by_true, by_found;  // shared point counts
  for (size_t i = 0; i < t_labels.size(); ++i) {
    if (t_labels[i] >= 0 && f_labels[i] >= 0) {
      ++by_true[t_labels[i]][f_labels[i]];
      ++by_found[f_labels[i]][t_labels[i]];
    }
  }
  auto split = [](const std::map<int, int>& shares) {
    int total = 0, big = 0;
    for (const auto& [k, v] : shares) total += v;
    for (const auto& [k, v] : shares) big += v >= kSegmentShare * total;
    return big >= 2;
  };
  for (const auto& [t, shares] : by_true) g.over_segmented += split(shares);
  for (const auto& [f, shares] : by_found) g.under_segmented += split(shares);
  stands_for->assign(model.parts.size(), -1);
  for (const auto& [f, shares] : by_found) {
    (*stands_for)[f] = std::max_element(shares.begin(), shares.end(), [](const auto& a, const auto& b) {
                         return a.second < b.second;
                       })->first;
  }
  return g;
}

// The true parts two found parts stand for, as an unordered pair.
std::set<int> mapped(const std::vector<int>& stands_for, int a, int b) { return {stands_for[a], stands_for[b]}; }

// True joints whose tracks coincide and that share a part are one pivot: three or more parts
// turning about one point (the random scene's links hinged at one anchor; scissors). Between
// any two of those parts the relative motion is a rotation about that point, so a joint found
// between any two of them is a true joint, and the truth's choice of k − 1 of the k(k − 1)/2
// pairs is one spanning tree among many. A pivot of k parts is found as far as the joints
// found between its parts span them: k minus their components, at most its k − 1 true joints.
// Coincident: within kPivotTolerance px plus both joints' constraint errors in every frame (the
// simulator hinges them at one anchor).
constexpr double kPivotTolerance = 0.01;

struct Pivot {
  std::set<int> parts;
  std::vector<int> joints;  // indices into truth.joints
};

std::vector<Pivot> pivots(const synth::Truth& truth) {
  const int n = static_cast<int>(truth.joints.size());
  auto coincide = [](const synth::TruthJoint& a, const synth::TruthJoint& b) {
    const double tolerance = kPivotTolerance + a.constraint_error + b.constraint_error;
    for (size_t t = 0; t < a.track.size(); ++t) {
      if ((a.track[t] - b.track[t]).norm() > tolerance) return false;
    }
    return true;
  };
  DisjointSets same(n);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const auto& ja = truth.joints[a];
      const auto& jb = truth.joints[b];
      const bool share = ja.parts[0] == jb.parts[0] || ja.parts[0] == jb.parts[1] || ja.parts[1] == jb.parts[0] ||
                         ja.parts[1] == jb.parts[1];
      if (share && coincide(ja, jb)) same.unite(a, b);
    }
  }
  std::map<int, Pivot> by_root;
  for (int k = 0; k < n; ++k) {
    Pivot& p = by_root[same.find(k)];
    p.parts.insert(truth.joints[k].parts.begin(), truth.joints[k].parts.end());
    p.joints.push_back(k);
  }
  std::vector<Pivot> out;
  for (auto& [r, p] : by_root) out.push_back(std::move(p));
  return out;
}

// The pairs of `pivot`'s parts among `found` (true-part pairs, in order of preference) that
// span them without a cycle, each once: the found joints that count for the pivot. Part ids
// are below `num_parts`.
std::vector<size_t> spanning(const Pivot& pivot, const std::vector<std::set<int>>& found, int num_parts) {
  DisjointSets joined(num_parts);
  std::vector<size_t> out;
  for (size_t k = 0; k < found.size(); ++k) {
    if (found[k].size() != 2) continue;
    const int a = *found[k].begin(), b = *found[k].rbegin();
    if (pivot.parts.count(a) && pivot.parts.count(b) && joined.unite(a, b)) out.push_back(k);
  }
  return out;
}

JointMetrics joint_metrics(const synth::Truth& truth, const Model& model, const std::vector<int>& stands_for) {
  JointMetrics jm;
  jm.true_joints = static_cast<int>(truth.joints.size());
  jm.found_joints = static_cast<int>(model.joints.size());
  std::vector<double> errors, relative;
  for (const synth::TruthJoint& tj : truth.joints) jm.matches.push_back({tj.parts, {-1, -1}, -1, kNaN});
  for (const Pivot& pivot : pivots(truth)) {
    // Each found joint's mean distance to the pivot; the nearest count first.
    const std::vector<Eigen::Vector2d>& at = truth.joints[pivot.joints[0]].track;
    std::vector<std::pair<double, size_t>> near;
    for (size_t k = 0; k < model.joints.size(); ++k) {
      const ModelJoint& fj = model.joints[k];
      const std::set<int> pair = mapped(stands_for, fj.parts[0], fj.parts[1]);
      if (pair.size() != 2 || !pivot.parts.count(*pair.begin()) || !pivot.parts.count(*pair.rbegin())) continue;
      // Over the frames the joint is seen in (a model from incomplete tracks has null elsewhere).
      double e = 0;
      int seen = 0;
      for (int t = 0; t < truth.frames; ++t) {
        if (fj.track[t].allFinite()) e += (fj.track[t] - at[t]).norm(), ++seen;
      }
      if (seen > 0) near.push_back({e / seen, k});
    }
    std::sort(near.begin(), near.end());
    std::vector<std::set<int>> pairs;
    for (const auto& [e, k] : near) pairs.push_back(mapped(stands_for, model.joints[k].parts[0], model.joints[k].parts[1]));
    for (size_t k : spanning(pivot, pairs, static_cast<int>(truth.parts.size()))) {
      errors.push_back(near[k].first);
      // The pivot's true joint between the pair's two parts, else its first one left unmatched
      // (coinciding joints of a pivot are matched by the parts they span, not one by one).
      int which = -1;
      for (int t : pivot.joints) {
        const std::set<int> parts(truth.joints[t].parts.begin(), truth.joints[t].parts.end());
        if (parts == pairs[k] && jm.matches[t].found < 0) which = t;
      }
      for (int t : pivot.joints) {
        if (which < 0 && jm.matches[t].found < 0) which = t;
      }
      if (which >= 0) {
        const ModelJoint& fj = model.joints[near[k].second];
        jm.matches[which].found = static_cast<int>(near[k].second);
        jm.matches[which].found_parts = fj.parts;
        jm.matches[which].error = near[k].first;
      }
      const std::set<int>& pair = pairs[k];
      const double length = 0.5 * (truth.parts[*pair.begin()].length + truth.parts[*pair.rbegin()].length);
      relative.push_back(length > 0 ? near[k].first / length : kNaN);
    }
  }
  jm.matched = static_cast<int>(errors.size());
  jm.recall = jm.true_joints ? static_cast<double>(jm.matched) / jm.true_joints : kNaN;
  jm.precision = jm.found_joints && truth.joints_given ? static_cast<double>(jm.matched) / jm.found_joints : kNaN;
  if (errors.empty()) {
    jm.error_mean = jm.error_median = jm.error_max = jm.relative_error_mean = kNaN;
    return jm;
  }
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const size_t k = sorted.size();
  jm.error_median = k % 2 ? sorted[k / 2] : 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]);
  jm.error_max = sorted.back();
  jm.error_mean = 0;
  for (double e : errors) jm.error_mean += e / k;
  jm.relative_error_mean = 0;
  for (double r : relative) jm.relative_error_mean += r / k;
  return jm;
}

// Tree edges, undirected; an edge between two parts of one pivot is a true edge as far as the
// pivot's found edges span its parts (see pivots()).
TreeMetrics tree_metrics(const synth::Truth& truth, const Model& model, const std::vector<int>& stands_for) {
  TreeMetrics tm;
  tm.true_edges = static_cast<int>(truth.joints.size());
  tm.found_edges = static_cast<int>(model.tree.size());
  std::vector<std::set<int>> pairs;
  for (const auto& [a, b] : model.tree) pairs.push_back(mapped(stands_for, a, b));
  const int num_parts = static_cast<int>(truth.parts.size());
  for (const Pivot& pivot : pivots(truth)) tm.matched += static_cast<int>(spanning(pivot, pairs, num_parts).size());
  tm.precision = tm.found_edges && truth.joints_given ? static_cast<double>(tm.matched) / tm.found_edges : kNaN;
  tm.recall = tm.true_edges ? static_cast<double>(tm.matched) / tm.true_edges : kNaN;
  return tm;
}

}  // namespace

const SettingsTable<ScoreOptions>& score_settings() {
  static const SettingsTable<ScoreOptions> table = {
      member_setting("background", &ScoreOptions::background, "", {},
                     "Score the background's points in the grouping metrics"),
      member_setting("unlabelled", &ScoreOptions::unlabelled, "", {},
                     "Score outliers and sliding points in the grouping metrics (right when unassigned)"),
  };
  return table;
}

Metrics score(const synth::Truth& truth, const Model& model, const ScoreOptions& options) {
  const PointLabels labels = point_labels(truth, model);
  Metrics m;
  std::vector<int> stands_for;
  m.grouping = grouping_metrics(truth, model, labels, options, &stands_for);
  m.joints = joint_metrics(truth, model, stands_for);
  m.tree = tree_metrics(truth, model, stands_for);
  return m;
}

const std::vector<MetricSpec>& metric_table() {
  using M = const Metrics&;
  static const std::vector<MetricSpec> table = {
      {"grouping.points", "count", Better::kNeither, "points scored", false, [](M m) { return double(m.grouping.points); }},
      {"grouping.misclassification", "fraction", Better::kLower, "misclassification", true,
       [](M m) { return m.grouping.misclassification; }},
      {"grouping.unassigned", "fraction", Better::kLower, "unassigned", false, [](M m) { return m.grouping.unassigned; }},
      {"grouping.split", "fraction", Better::kLower, "split off their part", false, [](M m) { return m.grouping.split; }},
      {"grouping.mixed", "fraction", Better::kLower, "mixed into another part", false, [](M m) { return m.grouping.mixed; }},
      {"grouping.ari", "", Better::kHigher, "adjusted Rand index", false, [](M m) { return m.grouping.ari; }},
      {"grouping.parts_found", "count", Better::kNeither, "parts found", false, [](M m) { return double(m.grouping.parts_found); }},
      {"grouping.parts_true", "count", Better::kNeither, "true parts", false, [](M m) { return double(m.grouping.parts_true); }},
      {"grouping.over_segmented", "count", Better::kLower, "over-segmented parts", false,
       [](M m) { return double(m.grouping.over_segmented); }},
      {"grouping.under_segmented", "count", Better::kLower, "under-segmented parts", false,
       [](M m) { return double(m.grouping.under_segmented); }},
      {"joints.true", "count", Better::kNeither, "true joints", false, [](M m) { return double(m.joints.true_joints); }},
      {"joints.found", "count", Better::kNeither, "joints found", false, [](M m) { return double(m.joints.found_joints); }},
      {"joints.matched", "count", Better::kHigher, "joints matched", false, [](M m) { return double(m.joints.matched); }},
      {"joints.recall", "", Better::kHigher, "joint recall", true, [](M m) { return m.joints.recall; }},
      {"joints.precision", "", Better::kHigher, "joint precision", true, [](M m) { return m.joints.precision; }},
      {"joints.error_mean", "px", Better::kLower, "joint error", true, [](M m) { return m.joints.error_mean; }},
      {"joints.error_median", "px", Better::kLower, "joint error (median)", false, [](M m) { return m.joints.error_median; }},
      {"joints.error_max", "px", Better::kLower, "joint error (max)", false, [](M m) { return m.joints.error_max; }},
      {"joints.relative_error_mean", "fraction", Better::kLower, "joint error / link length", false,
       [](M m) { return m.joints.relative_error_mean; }},
      {"joints.error_vs_oracle", "", Better::kLower, "joint error / oracle", true,
       [](M m) { return m.joints.error_vs_oracle; }},
      {"tree.true_edges", "count", Better::kNeither, "true tree edges", false, [](M m) { return double(m.tree.true_edges); }},
      {"tree.found_edges", "count", Better::kNeither, "tree edges found", false, [](M m) { return double(m.tree.found_edges); }},
      {"tree.matched", "count", Better::kHigher, "tree edges matched", false, [](M m) { return double(m.tree.matched); }},
      {"tree.precision", "", Better::kHigher, "tree precision", false, [](M m) { return m.tree.precision; }},
      {"tree.recall", "", Better::kHigher, "tree recall", true, [](M m) { return m.tree.recall; }},
  };
  return table;
}

const MetricSpec* find_metric(const std::string& name) {
  for (const MetricSpec& s : metric_table()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

nlohmann::ordered_json metric_table_to_json() {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const MetricSpec& s : metric_table()) {
    out.push_back({{"name", s.name},
                   {"unit", s.unit},
                   {"better", s.better == Better::kLower ? "lower" : s.better == Better::kHigher ? "higher" : "neither"},
                   {"label", s.label},
                   {"summary", s.summary}});
  }
  return out;
}

std::vector<MetricField> flatten(const Metrics& m) {
  std::vector<MetricField> out;
  for (const MetricSpec& s : metric_table()) out.push_back({&s, s.get(m)});
  return out;
}

nlohmann::ordered_json metrics_to_json(const Metrics& m) {
  nlohmann::ordered_json j;
  for (const MetricField& f : flatten(m)) {
    const std::string& name = f.spec->name;
    const size_t dot = name.find('.');
    auto& slot = j[name.substr(0, dot)][name.substr(dot + 1)];
    if (std::isnan(f.value)) {
      slot = nullptr;  // undefined: no joint matched, nothing to divide by
    } else if (f.spec->count()) {
      slot = static_cast<long>(f.value);
    } else {
      slot = f.value;
    }
  }
  auto& matches = j["joints"]["matches"] = nlohmann::ordered_json::array();
  for (const JointMatch& mt : m.joints.matches) {
    matches.push_back({{"true", mt.true_parts},
                       {"found", mt.found < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(mt.found_parts)},
                       {"error", std::isnan(mt.error) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(mt.error)}});
  }
  return j;
}

std::string brief_report(const Metrics& m) {
  // One line per group of the metric table, each value in its unit: fractions as percentages,
  // counts as integers, "–" where a metric is undefined (no joint matched, none found).
  std::ostringstream s;
  std::string group;
  for (const MetricField& f : flatten(m)) {
    const std::string& name = f.spec->name;
    const std::string g = name.substr(0, name.find('.'));
    s << (g == group ? ", " : (group.empty() ? "" : "\n") + g + ": ") << f.spec->label << " ";
    group = g;
    char buf[64];
    if (std::isnan(f.value)) {
      s << "–";
    } else if (f.spec->count()) {
      s << static_cast<long>(f.value);
    } else if (f.spec->unit == "fraction") {
      std::snprintf(buf, sizeof buf, "%.1f %%", 100 * f.value);
      s << buf;
    } else {
      std::snprintf(buf, sizeof buf, "%.3g", f.value);
      s << buf << (f.spec->unit.empty() ? "" : " " + f.spec->unit);
    }
  }
  s << "\n";
  for (const JointMatch& mt : m.joints.matches) {
    char buf[96];
    if (mt.found < 0) {
      std::snprintf(buf, sizeof buf, "  true joint %d-%d: not matched\n", mt.true_parts[0], mt.true_parts[1]);
    } else {
      std::snprintf(buf, sizeof buf, "  true joint %d-%d: matched by joint %d-%d, error %.3g px\n", mt.true_parts[0],
                    mt.true_parts[1], mt.found_parts[0], mt.found_parts[1], mt.error);
    }
    s << buf;
  }
  return s.str();
}

}  // namespace armature::eval
