// Stage 5b's bookkeeping of parts (motion.h), shared by its rounds (motion.cc) and its subspace
// steps (motion_subspace.cc): the points' Delaunay neighbours, the pairs of parts near enough to
// merge, the greedy merging, and parts kept, united and relabelled.
#pragma once

#include "armature/disjoint_sets.h"
#include "armature/parts.h"
#include "armature/triangulate.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

namespace armature::stage5b {

// A bound on the rounds of each iterated step (1–2b, 2e, 2f): each ends when a round leaves the
// parts as it found them, or after this many.
constexpr int kRounds = 8;

// Each point's Delaunay neighbours (with repeats).
inline std::vector<std::vector<int>> point_neighbours(const Triangulation& tri, int n) {
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& t : tri.triangles) {
    for (int k = 0; k < 3; ++k) {
      for (int m = 1; m < 3; ++m) neighbours[t[k]].push_back(t[(k + m) % 3]);
    }
  }
  return neighbours;
}

// The parts among which point i is assigned (steps 2, 2e and 2f): its own and its Delaunay
// neighbours', those that `offers` (a part id), ascending.
template <class Offers>
std::vector<int> nearby_parts(int i, const std::vector<int>& label, const std::vector<std::vector<int>>& neighbours,
                              Offers offers) {
  std::vector<int> c;
  if (label[i] >= 0 && offers(label[i])) c.push_back(label[i]);
  for (int j : neighbours[i]) {
    if (label[j] >= 0 && offers(label[j])) c.push_back(label[j]);
  }
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

// Each part's partners in `pairs`.
inline std::vector<std::set<int>> neighbour_sets(const std::set<std::pair<int, int>>& pairs, int num_parts) {
  std::vector<std::set<int>> out(num_parts);
  for (const auto& [a, b] : pairs) {
    out[a].insert(b);
    out[b].insert(a);
  }
  return out;
}

// The candidate pairs of step 1 among `num_parts` parts labelled by `label`: told the number of
// parts, every pair; else the nearby ones (motion.h).
inline std::set<std::pair<int, int>> candidate_pairs(const Triangulation& tri, const std::vector<int>& label,
                                                     int num_parts, bool told) {
  std::set<std::pair<int, int>> adjacent;
  if (told) {
    for (int a = 0; a < num_parts; ++a) {
      for (int b = a + 1; b < num_parts; ++b) adjacent.insert({a, b});
    }
    return adjacent;
  }
  // Unassigned points do not part their neighbours: the parts that one component of them
  // (joined by triangulation edges) touches are adjacent to each other, so that two pieces of a
  // thin link with a few unassigned points between them can still merge.
  const int n = static_cast<int>(label.size());
  DisjointSets gaps(n);
  for (const auto& [a, b] : tri.edges) {
    if (label[a] < 0 && label[b] < 0) gaps.unite(a, b);
  }
  std::map<int, std::set<int>> touched;  // by the gap component's representative
  for (const auto& [a, b] : tri.edges) {
    const int la = label[a], lb = label[b];
    if (la >= 0 && lb >= 0) {
      if (la != lb) adjacent.insert({std::min(la, lb), std::max(la, lb)});
    } else if (la >= 0) {
      touched[gaps.find(b)].insert(la);
    } else if (lb >= 0) {
      touched[gaps.find(a)].insert(lb);
    }
  }
  auto all_pairs_of = [&adjacent](const std::set<int>& parts) {
    for (auto a = parts.begin(); a != parts.end(); ++a) {
      for (auto b = std::next(a); b != parts.end(); ++b) adjacent.insert({*a, *b});
    }
  };
  for (const auto& [gap, around] : touched) all_pairs_of(around);
  // Parts that share a neighbour are candidates too: a link that another body crosses in the
  // image shows as pieces on either side of it, which no edge joins.
  for (const std::set<int>& neighbours : neighbour_sets(adjacent, num_parts)) all_pairs_of(neighbours);
  return adjacent;
}

// Greedy merging over the candidate pairs `adjacent`, the least cost first (ties: the lower
// ids), while it is at most `limit`: `cost(a, b, r_a, r_b)` of two parts' sums and residuals,
// `fit(&s)` a merged part's residual (which may note in s what it found). The heap holds each
// pair's cost as computed at its parts' versions; a merge bumps the surviving part's version,
// which makes its older entries stale, and pushes its new costs. Merged sums and residuals are
// left at the survivors, each set's lowest id. With `keep` > 0 the limit is ignored and the
// merging stops when `keep` parts are left.
template <class Sums, class Cost, class Fit>
int merge_greedily(const std::set<std::pair<int, int>>& adjacent, double limit, int keep, std::vector<Sums>* sums,
                   std::vector<double>* residual, DisjointSets* merged_into, int threads, const Cost& cost_of,
                   const Fit& fit) {
  const int num_parts = static_cast<int>(sums->size());
  if (keep > 0) limit = std::numeric_limits<double>::infinity();
  std::vector<std::set<int>> adjacent_parts = neighbour_sets(adjacent, num_parts);
  struct Candidate {
    double cost;
    int a, b;          // a < b, current roots when pushed
    int version_a, version_b;
    bool operator>(const Candidate& o) const { return std::tie(cost, a, b) > std::tie(o.cost, o.a, o.b); }
  };
  auto cost = [&](int a, int b) { return cost_of((*sums)[a], (*sums)[b], (*residual)[a], (*residual)[b]); };
  std::vector<int> version(num_parts, 0);
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap;
  {
    const std::vector<std::pair<int, int>> pairs(adjacent.begin(), adjacent.end());
    std::vector<double> d(pairs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (size_t k = 0; k < pairs.size(); ++k) {
      const auto [a, b] = pairs[k];
      d[k] = cost(a, b);
    }
    for (size_t k = 0; k < pairs.size(); ++k) heap.push({d[k], pairs[k].first, pairs[k].second, 0, 0});
  }
  int merges = 0;
  while (!heap.empty() && heap.top().cost <= limit && (keep == 0 || num_parts - merges > keep)) {
    const Candidate c = heap.top();
    heap.pop();
    if (merged_into->find(c.a) != c.a || merged_into->find(c.b) != c.b || version[c.a] != c.version_a ||
        version[c.b] != c.version_b) {
      continue;
    }
    const int a = c.a, b = c.b;  // b joins a
    (*sums)[a].add((*sums)[b]);
    (*sums)[b] = Sums();
    (*residual)[a] = fit(&(*sums)[a]);
    merged_into->unite(a, b);
    ++version[a];
    ++merges;
    adjacent_parts[a].erase(b);
    for (int o : adjacent_parts[b]) {
      if (o == a) continue;
      adjacent_parts[o].erase(b);
      adjacent_parts[o].insert(a);
      adjacent_parts[a].insert(o);
    }
    adjacent_parts[b].clear();
    // A few neighbours: one thread (a parallel region per merge would cost more than it saves).
    for (int o : adjacent_parts[a]) {
      const double d = cost(a, o);
      heap.push({d, std::min(a, o), std::max(a, o), version[std::min(a, o)], version[std::max(a, o)]});
    }
  }
  return merges;
}

// result->unassigned from its labels: the points in no part, ascending.
inline void list_unassigned(PartsResult* result) {
  result->unassigned.clear();
  for (size_t i = 0; i < result->part_of_point.size(); ++i) {
    if (result->part_of_point[i] < 0) result->unassigned.push_back(static_cast<int>(i));
  }
}

// The parts of `from` that `label` gives at least `least` points, with those points, into
// `parts`, in order; the others' points are unassigned. Returns each part's new id (−1: gone)
// and relabels `label`.
inline std::vector<int> keep_parts(size_t least, std::vector<Part> from, std::vector<Part>* parts,
                                   std::vector<int>* label) {
  std::vector<std::vector<int>> points(from.size());
  for (size_t i = 0; i < label->size(); ++i) {
    if ((*label)[i] >= 0) points[(*label)[i]].push_back(static_cast<int>(i));
  }
  parts->clear();
  std::vector<int> new_id(from.size(), -1);
  for (size_t p = 0; p < from.size(); ++p) {
    if (points[p].size() < least) continue;
    new_id[p] = static_cast<int>(parts->size());
    from[p].points = std::move(points[p]);
    parts->push_back(std::move(from[p]));
  }
  for (int& l : *label) l = l >= 0 ? new_id[l] : -1;
  return new_id;
}

// The parts and their sums that `merged_into` unites (a set's representative is its lowest
// id), in the order of their lowest former id, into `merged`: the union of their triangles and
// frame points, the triangle-weighted mean of their orientation signals (as the pyramid's
// contraction would), the least object id. Returns each former part's new id.
template <class Sums>
std::vector<int> unite_parts(DisjointSets* merged_into, std::vector<Part>* parts, std::vector<Sums>* sums,
                             std::vector<Part>* merged, std::vector<Sums>* merged_sums) {
  const int num_parts = static_cast<int>(parts->size());
  std::vector<int> new_id(num_parts, -1);
  for (int p = 0; p < num_parts; ++p) {
    Part& part = (*parts)[p];
    const int r = merged_into->find(p);
    if (r == p) {
      new_id[p] = static_cast<int>(merged->size());
      merged->push_back(std::move(part));
      merged_sums->push_back(std::move((*sums)[p]));
      merged->back().orientation *= static_cast<double>(merged->back().triangles.size());
    } else {
      Part& into = (*merged)[new_id[r]];
      into.orientation += static_cast<double>(part.triangles.size()) * part.orientation;
      into.triangles.insert(into.triangles.end(), part.triangles.begin(), part.triangles.end());
      into.frame_points.insert(into.frame_points.end(), part.frame_points.begin(), part.frame_points.end());
      into.object = std::min(into.object, part.object);
      new_id[p] = new_id[r];
    }
  }
  for (Part& part : *merged) {
    if (!part.triangles.empty()) part.orientation /= static_cast<double>(part.triangles.size());
    std::sort(part.triangles.begin(), part.triangles.end());
    std::sort(part.frame_points.begin(), part.frame_points.end());
    part.frame_points.erase(std::unique(part.frame_points.begin(), part.frame_points.end()), part.frame_points.end());
  }
  return new_id;
}

}  // namespace armature::stage5b
