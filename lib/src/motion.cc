// Stage 5b — merging parts that one rigid motion explains, and assigning points by motion.
#include "armature/motion.h"

#include "armature/disjoint_sets.h"
#include "decision_frames.h"
#include "median.h"
#include "motion_fits.h"
#include "motion_split.h"
#include "ordered_residuals.h"
#include "subspace.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

namespace armature {
namespace {

using namespace motion_fits;

// The residuals of `f.own` under each part's trimmed fit, reweighted to the points within twice
// the median residual (the noise scale is not known yet).
template <class Sums>
std::vector<double> trimmed_own(const Trajectories& tracks, const PartsResult& parts, const Fits<Sums>& f,
                                Complex origin, int threads) {
  std::vector<double> own = f.own;
  const int num_parts = static_cast<int>(parts.parts.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_parts; ++p) {
    const std::vector<int>& points = parts.parts[p].points;
    if (freedom(f.sums[p]) == 0 || points.empty()) continue;
    std::vector<double> e;
    for (int i : points) e.push_back(own[i]);
    trimmed_fit<Sums>(tracks, f.sample, origin, points, motion_of(f.sums[p]),
                [](const std::vector<double>& r) { return 2 * upper_median(r); }, &e);
    for (size_t k = 0; k < points.size(); ++k) own[points[k]] = e[k];
  }
  return own;
}

// The median of the residuals ≥ 0, or −1 when there are none.
double noise_of(const std::vector<double>& own) {
  std::vector<double> v;
  for (double e : own) {
    if (e >= 0) v.push_back(e);
  }
  return v.empty() ? -1 : upper_median(std::move(v));
}

// The noise scale: the median residual of each object's points (the filter's objects; seeds,
// which have objects of their own, are left out), then the upper median over objects, so that
// one object tracked far more precisely than the others (a still background, thousands of KLT
// tracks at 0.02 px) does not set the scale for the bodies in front of it; the median over
// every point when no object has a residual. Only parts of at least `min_triangles` triangles,
// the parts the method keeps, speak for their object: each object has one vote, and a fragment
// of one triangle whose two points straddle a hinge would otherwise be an object of its own
// and, as the larger of two medians, set the scale for every body.
double object_noise(const PartsResult& parts, const std::vector<double>& own, int num_objects, int min_triangles) {
  std::vector<std::vector<double>> by_object(num_objects);
  for (const Part& part : parts.parts) {
    if (part.object >= num_objects) continue;  // a seed
    if (static_cast<int>(part.triangles.size()) < min_triangles) continue;  // a fragment
    for (int i : part.points) by_object[part.object].push_back(own[i]);
  }
  std::vector<double> medians;
  for (const auto& e : by_object) {
    if (const double m = noise_of(e); m >= 0) medians.push_back(m);
  }
  return medians.empty() ? noise_of(own) : upper_median(std::move(medians));
}

// The points in no part (label −1) that the triangulation's rigid edges (Δ(e) below the
// filter's threshold) join, as sets.
DisjointSets rigid_edge_sets(const Triangulation& tri, const FilterResult& filter, const std::vector<int>& label) {
  DisjointSets sets(static_cast<int>(label.size()));
  for (size_t e = 0; e < tri.edges.size(); ++e) {
    const auto [a, b] = tri.edges[e];
    if (label[a] < 0 && label[b] < 0 && filter.length_variation[e] < filter.threshold) sets.unite(a, b);
  }
  return sets;
}

// New parts of the points in no part (label −1) that `sets` join, wherever a set has at least
// `least` points; each has no triangles, an object of its own and ids from parts->size() on.
void add_seeds(DisjointSets sets, int frames, int num_objects, int least, std::vector<int>* label,
               std::vector<Part>* parts) {
  const int n = static_cast<int>(label->size());
  std::map<int, std::vector<int>> components;  // by lowest point
  for (int i = 0; i < n; ++i) {
    if ((*label)[i] < 0) components[sets.find(i)].push_back(i);
  }
  int next_object = num_objects;
  for (const Part& q : *parts) next_object = std::max(next_object, q.object + 1);
  for (auto& [lowest, points] : components) {
    if (static_cast<int>(points.size()) < least) continue;
    Part seed;
    seed.points = std::move(points);
    seed.frame_points = seed.points;
    seed.orientation = Eigen::VectorXd::Zero(frames);
    seed.object = next_object++;
    for (int i : seed.points) (*label)[i] = static_cast<int>(parts->size());
    parts->push_back(std::move(seed));
  }
}


// Each point's Delaunay neighbours (with repeats).
std::vector<std::vector<int>> point_neighbours(const Triangulation& tri, int n) {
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
std::vector<std::set<int>> neighbour_sets(const std::set<std::pair<int, int>>& pairs, int num_parts) {
  std::vector<std::set<int>> out(num_parts);
  for (const auto& [a, b] : pairs) {
    out[a].insert(b);
    out[b].insert(a);
  }
  return out;
}

// The candidate pairs of step 1 among `num_parts` parts labelled by `label`: told the number of
// parts, every pair; else the nearby ones (motion.h).
std::set<std::pair<int, int>> candidate_pairs(const Triangulation& tri, const std::vector<int>& label, int num_parts,
                                              bool told) {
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

// The merging of step 1 (and 2c) over the candidate pairs `adjacent`. Not told, whether two
// parts are one body is the question: the excess d, a displacement per point, at most `limit`.
// Told the number of parts (`keep` > 0), the K parts that explain the points best are: the
// merge that adds the least to the total residual, d² · n_A n_B / (n_A + n_B) per frame (Ward's
// criterion), so that a few stray points do not outweigh a body.
template <class Sums>
int merge_parts(const std::set<std::pair<int, int>>& adjacent, double limit, int keep, std::vector<Sums>* sums,
                std::vector<double>* residual, DisjointSets* merged_into, int threads) {
  auto cost = [keep](const Sums& a, const Sums& b, double ra, double rb) {
    const double d = excess(a, b, ra, rb);
    if (keep == 0) return d;
    return d * d * a.n * b.n / (a.n + b.n);
  };
  return merge_greedily(adjacent, limit, keep, sums, residual, merged_into, threads, cost,
                        [](const Sums* s) { return s->residual(); });
}

// The points in no part (label −1) grouped as step 1 merges parts, from one point each: two
// groups that share a triangulation edge merge while one planar rigid motion explains them
// within `limit` (for two points, about the RMS change of their distance). Unlike the rigid
// edges' components, a chain of near-rigid edges across a hinge does not join two links: each
// merge must fit the whole group.
DisjointSets motion_sets(const Trajectories& tracks, const Triangulation& tri, const std::vector<int>& sample,
                         Complex origin, double limit, const std::vector<int>& label) {
  const int n = static_cast<int>(label.size());
  std::vector<int> loose, index(n, -1);
  for (int i = 0; i < n; ++i) {
    if (label[i] < 0) {
      index[i] = static_cast<int>(loose.size());
      loose.push_back(i);
    }
  }
  std::vector<RigidSums> sums(loose.size(), RigidSums(sample.size()));
  for (size_t k = 0; k < loose.size(); ++k) sums[k].add_point(tracks, sample, loose[k], origin);
  std::vector<double> residual(loose.size(), 0);
  std::set<std::pair<int, int>> pairs;
  for (const auto& [a, b] : tri.edges) {
    if (index[a] >= 0 && index[b] >= 0) pairs.insert({index[a], index[b]});
  }
  DisjointSets merged(static_cast<int>(loose.size()));
  merge_parts(pairs, limit, 0, &sums, &residual, &merged, 1);
  DisjointSets sets(n);
  for (size_t k = 0; k < loose.size(); ++k) sets.unite(loose[merged.find(static_cast<int>(k))], loose[k]);
  return sets;
}

// result->unassigned from its labels: the points in no part, ascending.
void list_unassigned(PartsResult* result) {
  result->unassigned.clear();
  for (size_t i = 0; i < result->part_of_point.size(); ++i) {
    if (result->part_of_point[i] < 0) result->unassigned.push_back(static_cast<int>(i));
  }
}

// The parts of `from` that `label` gives at least `least` points, with those points, into
// `parts`, in order; the others' points are unassigned. Returns each part's new id (−1: gone)
// and relabels `label`.
std::vector<int> keep_parts(size_t least, std::vector<Part> from, std::vector<Part>* parts, std::vector<int>* label) {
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

// Rounds of steps 1, 2 and 2b under one model; returns the number of merges. The rounds end
// when one leaves the parts as it found them, or after kRounds, a bound. Told the number of
// parts (`told` > 0), one round of step 2c instead.
constexpr int kRounds = 8;
template <class Sums>
int merge_and_assign(const Trajectories& tracks, const Triangulation& tri, const FilterResult& filter,
                     const MotionOptions& options, int min_triangles, int told, Fits<Sums> fits, double noise,
                     Complex origin, PartsResult* result, int threads) {
  std::vector<Part>& parts = result->parts;
  const int n = tracks.num_points();
  const std::vector<int>& sample = fits.sample;
  std::vector<Sums> sums = std::move(fits.sums);
  std::vector<double> residual = std::move(fits.residual);
  std::vector<int> label = result->part_of_point;
  const std::vector<std::vector<int>> neighbours = point_neighbours(tri, n);
  const double assign_limit = options.assign_scale * noise;
  int merges = 0;
  const bool telling = told > 0;
  for (int round = 0;; ++round) {
    // 1. Merging.
    const int num_parts = static_cast<int>(parts.size());
    DisjointSets merged_into(num_parts);  // a set's representative is its lowest id, the survivor
    merges += merge_parts(candidate_pairs(tri, label, num_parts, telling), options.merge_scale * noise,
                          telling ? told : 0, &sums, &residual, &merged_into, threads);

    std::vector<Part> merged;
    std::vector<Sums> merged_sums;
    std::vector<int> new_id = unite_parts(&merged_into, &parts, &sums, &merged, &merged_sums);
    // Parts still smaller than min_triangles go; their points are assigned below like the rest.
    {
      std::vector<int> kept_id(merged.size(), -1);
      size_t kept = 0;
      for (size_t p = 0; p < merged.size(); ++p) {
        // Seeds (steps 0 and 2b) have no triangles to count; assignment decides whether they
        // keep points.
        const int triangles = static_cast<int>(merged[p].triangles.size());
        if ((triangles > 0 && triangles < min_triangles && !telling) || freedom(merged_sums[p]) == 0) {
          continue;
        }
        kept_id[p] = static_cast<int>(kept);
        if (kept != p) {
          merged[kept] = std::move(merged[p]);
          merged_sums[kept] = std::move(merged_sums[p]);
        }
        ++kept;
      }
      merged.resize(kept);
      merged_sums.resize(kept);
      for (int& id : new_id) id = id >= 0 ? kept_id[id] : -1;
    }
    const int num_merged = static_cast<int>(merged.size());
    // Each part's motion for the assignment is its fit to its points within assign_scale · s
    // (trimmed_fit): a point it took by mistake, or one the tracker lost, must not drag it off
    // the body it follows.
    std::vector<std::vector<int>> members(num_merged);
    for (int i = 0; i < n; ++i) {
      if (label[i] >= 0 && new_id[label[i]] >= 0) members[new_id[label[i]]].push_back(i);
    }
    std::vector<decltype(motion_of(Sums()))> motions(num_merged);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int p = 0; p < num_merged; ++p) {
      motions[p] = motion_of(merged_sums[p]);
      if (members[p].empty() || static_cast<double>(members[p].size()) != merged_sums[p].n) continue;
      std::vector<double> e;
      for (int i : members[p]) e.push_back(point_residual(tracks, sample, i, motions[p], origin) * freedom(merged_sums[p]));
      motions[p] = trimmed_fit<Sums>(tracks, sample, origin, members[p], std::move(motions[p]),
                               [assign_limit](const std::vector<double>&) { return assign_limit; }, &e);
    }

    // 2. Assignment: the best-fitting part among the point's own and its Delaunay neighbours',
    // repeated from the points assigned so far until no point changes, so that a point whose
    // neighbours had no part (their triangles were too few) is still reached.
    const std::vector<int> before = label;  // in this round's ids before merging
    for (int& l : label) l = l >= 0 ? new_id[l] : -1;
    // Motions do not change while points are assigned: each (point, part) residual is computed once.
    std::vector<std::vector<std::pair<int, double>>> known(n);
    for (int pass = 0; pass < 64; ++pass) {  // a bound, should labels ever cycle
      std::vector<int> next = label;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
      for (int i = 0; i < n; ++i) {
        std::vector<int> c;
        if (telling) {
          c.resize(num_merged);
          std::iota(c.begin(), c.end(), 0);
        } else {
          c = nearby_parts(i, label, neighbours, [](int) { return true; });
        }
        int best_part = -1;
        double best = std::numeric_limits<double>::infinity();
        for (int p : c) {
          auto at = std::find_if(known[i].begin(), known[i].end(), [p](const auto& k) { return k.first == p; });
          if (at == known[i].end()) {
            known[i].push_back({p, point_residual(tracks, sample, i, motions[p], origin)});
            at = known[i].end() - 1;
          }
          if (at->second < best) {  // ties: the lower part id
            best = at->second;
            best_part = p;
          }
        }
        next[i] = best <= assign_limit || telling ? best_part : -1;
      }
      if (next == label) break;
      label.swap(next);
    }

    // Parts left without points go; ids follow the merged order.
    const std::vector<int> final_id = keep_parts(1, std::move(merged), &parts, &label);
    bool settled = num_merged == num_parts && static_cast<int>(parts.size()) == num_parts;
    for (int i = 0; settled && i < n; ++i) settled = label[i] == (before[i] >= 0 ? final_id[new_id[before[i]]] : -1);

    // 2b. Re-seeding. The unassigned points that Delaunay edges join make new parts, wherever
    // the model's fit leaves them at least half their freedom: a part that the pyramid took
    // across two bodies keeps the one its fit follows and loses the other's points, which
    // become a part of their own here. Then every part's motion is refitted to its points,
    // and the rounds go on until one leaves the parts as it found them.
    if (telling || settled || round + 1 == kRounds) break;
    // The least component is the fewest points whose fit leaves them some freedom (two under
    // the planar model: a rigid motion is fixed by two points, and the distance between them
    // is what it tests). Sparse tracks give a thin link only a few points; whether they are a
    // body is for the assignment of the next round to decide, as for every part.
    if (options.rigid_frames) {  // which gives seeds their frames, as in step 0
      DisjointSets sets = options.model == MotionModel::kAffine
                                    ? rigid_edge_sets(tri, filter, label)
                                    : motion_sets(tracks, tri, sample, origin, options.merge_scale * noise, label);
      add_seeds(std::move(sets), tracks.num_frames, filter.num_objects, least_fit<Sums>(), &label, &parts);
    }
    sum_parts(tracks, parts, sample, origin, threads, &sums, &residual);  // the refit
  }
  // A part left with one point has no rigid frame (step 3 frames a part by its points): it goes,
  // its point unassigned. (Within the rounds it stays, for the next round to merge into a
  // neighbour or drop; without rigid_frames its triangles' corners frame it.)
  if (options.rigid_frames) keep_parts(2, std::move(parts), &parts, &label);
  result->part_of_point = label;
  list_unassigned(result);
  return merges;
}

// What steps 2d (its restoring), 2e and 2f share, built once for them: the subspaces' decision
// frames, the points' Delaunay neighbours, the fewest points a subspace is fitted to and the
// noise per coordinate, σ² = s²/2.
struct SubspaceSetting {
  std::vector<int> sample;
  std::vector<std::vector<int>> neighbours;
  size_t fitted_least;
  double variance;
  SubspaceSetting(const Trajectories& tracks, const Triangulation& tri, double noise)
      : sample(decision_frames(tracks.num_frames, kSubspaceFrames)),
        neighbours(point_neighbours(tri, tracks.num_points())),
        fitted_least(static_cast<size_t>(least_fit<SubspaceSums>())),
        variance(noise * noise / 2) {}
};

// 2d, first (not told): the pyramid's parts whose points the rounds left mostly without a body
// (unassigned, or in parts of fewer than c.fitted_least points, too few for a subspace) are
// restored, with those points, wherever their subspace's fit at c.sample leaves them at least
// half their freedom. Where a body turns in depth the planar rounds turn every point of it
// away and re-seed it in pairs, which no subspace can test; the pyramid's parts grew on its
// rigid triangles, and their subspaces can. Fewer points are no test of one body: a pyramid's
// part of five points across two sparse links, each of which the rounds gave a small part of
// its own, stays undone. The points the rounds gave to larger parts stay there. Returns the
// number restored.
int restore_parts(const std::vector<Part>& pyramid, const SubspaceSetting& c, bool rigid_frames,
                  PartsResult* result) {
  // n D ≤ 2 (n − 1 − d)(D − d) (freedom, squared, at most 2), which no n meets when D ≤ 2d.
  const size_t fitted = c.fitted_least;
  const double d = kSubspaceDim, dims = 2.0 * static_cast<double>(c.sample.size());
  if (dims <= 2 * d) return 0;
  const size_t least = std::max(fitted, static_cast<size_t>(std::ceil(2 * (1 + d) * (dims - d) / (dims - 2 * d))));
  std::vector<Part>& parts = result->parts;
  std::vector<int>& label = result->part_of_point;
  std::vector<size_t> size(parts.size());
  for (size_t p = 0; p < parts.size(); ++p) size[p] = parts[p].points.size();
  auto loose = [&](int i) { return label[i] < 0 || size[label[i]] < fitted; };
  int restored = 0;
  for (const Part& from : pyramid) {
    if (from.triangles.empty()) continue;  // a seed of step 0, not the pyramid's
    std::vector<int> points;
    for (int i : from.points) {
      if (loose(i)) points.push_back(i);
    }
    if (points.size() < least || 2 * points.size() <= from.points.size()) continue;
    for (int i : points) label[i] = static_cast<int>(parts.size());
    Part part = from;
    part.points = points;
    part.frame_points = std::move(points);
    parts.push_back(std::move(part));
    size.push_back(parts.back().points.size());
    ++restored;
  }
  if (restored == 0) return 0;
  keep_parts(rigid_frames ? 2 : 1, std::move(parts), &parts, &label);
  list_unassigned(result);
  return restored;
}

// 2d. Not told, once the rounds end: nearby parts that one affine subspace of no more
// dimensions than either's own explains better than two merge, each group charged per
// dimension its fit takes what that dimension takes from pure noise (penalised_residual, as in
// step 2c's choice among groupings); the pair that lowers the total most first, while one does.
// Under an affine camera the pieces of one body that turns in depth, which no planar rigid
// motion explains whole, lie in one subspace, and each spans it; two links hinged together, or
// two bodies moving apart, need more dimensions than either and stay apart. Returns the number
// of merges.
struct DimensionedSums {
  SubspaceSums sums;
  int dim = 0;  // of its fit
  void add(const DimensionedSums& o) {
    sums.add(o.sums);
    dim = std::max(dim, o.dim);
  }
};

int merge_by_subspace(const Trajectories& tracks, const Triangulation& tri, double noise, Complex origin,
                      PartsResult* result, int threads) {
  std::vector<Part>& parts = result->parts;
  const int num_parts = static_cast<int>(parts.size());
  if (num_parts < 2) return 0;
  const double variance = noise * noise / 2;
  std::vector<SubspaceSums> fitted;
  sum_parts(tracks, parts, decision_frames(tracks.num_frames, kSubspaceFrames), origin, threads, &fitted, nullptr);
  std::vector<DimensionedSums> sums(num_parts);
  std::vector<double> residual(num_parts);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_parts; ++p) {
    sums[p].sums = std::move(fitted[p]);
    residual[p] = penalised_residual(sums[p].sums, variance, kSubspaceDim, &sums[p].dim);
  }
  auto gain = [variance](const DimensionedSums& a, const DimensionedSums& b, double ra, double rb) {
    SubspaceSums u = a.sums;
    u.add(b.sums);
    return penalised_residual(u, variance, std::max(a.dim, b.dim)) - ra - rb;
  };
  auto fit = [variance](DimensionedSums* s) { return penalised_residual(s->sums, variance, s->dim, &s->dim); };
  // Only parts the affine model fits with freedom left: a subspace holds any d + 1 points, so
  // the dimension of a smaller part says nothing of its body.
  std::set<std::pair<int, int>> pairs;
  for (const auto& [a, b] : candidate_pairs(tri, result->part_of_point, num_parts, false)) {
    if (freedom(sums[a].sums) > 0 && freedom(sums[b].sums) > 0) pairs.insert({a, b});
  }
  DisjointSets merged_into(num_parts);
  const int merges = merge_greedily(pairs, 0.0, 0, &sums, &residual, &merged_into, threads, gain, fit);
  if (merges == 0) return 0;
  std::vector<Part> merged;
  std::vector<DimensionedSums> merged_sums;
  const std::vector<int> new_id = unite_parts(&merged_into, &parts, &sums, &merged, &merged_sums);
  for (int& l : result->part_of_point) l = l >= 0 ? new_id[l] : -1;
  keep_parts(1, std::move(merged), &parts, &result->part_of_point);
  return merges;
}

// The affine subspace of `points` at the frames `sample`, at the dimension d ≤ 3 that their
// charged residual picks (penalised_residual, σ² = variance); `sums` (if not null) their sums.
Subspace fit_subspace(const Trajectories& tracks, const std::vector<int>& sample, const std::vector<int>& points,
                      double variance, Complex origin, SubspaceSums* sums_out = nullptr) {
  SubspaceSums sums(sample.size());
  for (int i : points) sums.add_point(tracks, sample, i, origin);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(sums.scatter());
  int dim = kSubspaceDim;
  penalised_residual(solver.eigenvalues(), sums.n, variance, kSubspaceDim, &dim);
  Subspace space{sums.sy / sums.n, solver.eigenvectors().rightCols(dim)};
  if (sums_out) *sums_out = std::move(sums);
  return space;
}

// 2e. After 2d (not told), or on the grouping 2c chose (told): each point goes to the part
// whose affine subspace, at the dimension its charged residual picks (penalised_residual),
// explains its trajectory best among its own part's and its Delaunay neighbours' parts; the
// subspaces are refitted to the points they gained and lost until no point moves (k-subspaces,
// at most kRounds times). The planar
// rounds assigned each point by a rigid motion, which a body turning in depth or bending
// elastically only approximates, and near a boundary the wrong body's motion can fit better;
// its subspace describes the body's motion as it is. Only parts of at least five points have
// a subspace to offer (a subspace of dimension 3 holds any four), and the points of smaller
// parts stay where they are, so that a sparse link keeps its own. The points that the rounds
// left unassigned, which no nearby part's rigid motion explains within assign_scale · s, stay
// so: a subspace has more freedom than a rigid motion, and near a hinge the neighbouring
// link's explains them well enough, while the part's rigid frames (step 3) would follow them.
void assign_by_subspace(const Trajectories& tracks, const SubspaceSetting& c, size_t least, Complex origin,
                        PartsResult* result, int threads) {
  const int n = tracks.num_points();
  std::vector<int>& label = result->part_of_point;
  std::vector<Part>& parts = result->parts;
  // Each part's subspace, refitted only when its points changed. Parts keep their ids through
  // the rounds (one left without points has none to fit); the empty go at the end.
  const int num_parts = static_cast<int>(parts.size());
  std::vector<Subspace> spaces(num_parts);
  std::vector<char> fitted(num_parts, 0), stale(num_parts, 1);
  for (int round = 0; round < kRounds; ++round) {
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int p = 0; p < num_parts; ++p) {
      if (!stale[p]) continue;
      fitted[p] = parts[p].points.size() >= c.fitted_least;
      if (!fitted[p]) continue;
      spaces[p] = fit_subspace(tracks, c.sample, parts[p].points, c.variance, origin);
    }
    std::vector<int> next = label;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
    for (int i = 0; i < n; ++i) {
      if (label[i] < 0 || !fitted[label[i]]) continue;
      double best = std::numeric_limits<double>::infinity();
      for (int p : nearby_parts(i, label, c.neighbours, [&fitted](int p) { return fitted[p] != 0; })) {
        const double e = point_residual(tracks, c.sample, i, spaces[p], origin);
        if (e < best) {  // ties: the lower part id
          best = e;
          next[i] = p;
        }
      }
    }
    if (next == label) break;
    std::fill(stale.begin(), stale.end(), 0);
    for (int i = 0; i < n; ++i) {
      if (next[i] != label[i]) stale[label[i]] = stale[next[i]] = 1;
    }
    label.swap(next);
    keep_parts(0, std::move(parts), &parts, &label);  // every part, its points from the labels
  }
  keep_parts(least, std::move(parts), &parts, &label);
  list_unassigned(result);
}

// 2f. Not told, after 2e: the parts too small for a subspace of their own (fewer than five
// points) and the unassigned points join the nearby part whose subspace explains them within
// assign_scale times the part's own points' median residual (freedom-corrected, `freedom`):
// where a body's motion is not a planar rigid one (it turns in depth), the rounds leave it in
// small pieces and loose points that no rigid motion explains within assign_scale · s, and its
// largest piece's subspace explains them as well as it explains its own points. A small part
// joins whole (every point within), the part that explains its worst point best. The joined
// parts refit their subspaces and the rest are offered again, until none joins (at most kRounds
// times). The scale is the part's own residual, not s: a sparse link next to another, or a
// point at a hinge, lies further from the neighbour's subspace than its points do.
void join_by_subspace(const Trajectories& tracks, const SubspaceSetting& c, double scale, size_t least, Complex origin,
                      PartsResult* result, std::vector<char>* joined, int threads) {
  const int n = tracks.num_points();
  joined->assign(n, 0);
  std::vector<int>& label = result->part_of_point;
  std::vector<Part>& parts = result->parts;
  const int num_parts = static_cast<int>(parts.size());
  std::vector<Subspace> spaces(num_parts);
  std::vector<double> limit(num_parts, -1);  // −1: no subspace
  std::vector<char> stale(num_parts, 1);
  DisjointSets into(num_parts);
  for (int round = 0; round < kRounds; ++round) {
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int p = 0; p < num_parts; ++p) {
      if (!stale[p] || parts[p].points.size() < c.fitted_least) continue;
      SubspaceSums sums;
      spaces[p] = fit_subspace(tracks, c.sample, parts[p].points, c.variance, origin, &sums);
      limit[p] = scale * median_residual(tracks, c.sample, parts[p].points, spaces[p], origin) * freedom(sums);
    }
    // The units offered: each small part's points, each unassigned point.
    std::vector<std::vector<int>> units;
    std::vector<int> unit_part;  // −1 for an unassigned point
    for (int p = 0; p < num_parts; ++p) {
      if (limit[p] < 0 && !parts[p].points.empty()) {
        units.push_back(parts[p].points);
        unit_part.push_back(p);
      }
    }
    for (int i = 0; i < n; ++i) {
      if (label[i] < 0) {
        units.push_back({i});
        unit_part.push_back(-1);
      }
    }
    const int num_units = static_cast<int>(units.size());
    std::vector<int> host(num_units, -1);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int u = 0; u < num_units; ++u) {
      std::set<int> offers;
      for (int i : units[u]) {
        for (int p : nearby_parts(i, label, c.neighbours, [&limit](int p) { return limit[p] >= 0; })) offers.insert(p);
      }
      double best = std::numeric_limits<double>::infinity();
      for (int p : offers) {  // ascending: ties go to the lower part id
        double worst = 0;
        for (int i : units[u]) worst = std::max(worst, point_residual(tracks, c.sample, i, spaces[p], origin));
        if (worst < best && worst <= limit[p]) {
          best = worst;
          host[u] = p;
        }
      }
    }
    std::fill(stale.begin(), stale.end(), 0);
    bool any = false;
    for (int u = 0; u < num_units; ++u) {
      if (host[u] < 0) continue;
      any = true;
      stale[host[u]] = 1;
      for (int i : units[u]) {
        label[i] = host[u];
        (*joined)[i] = 1;
      }
      if (unit_part[u] >= 0) into.unite(unit_part[u], host[u]);
    }
    if (!any) break;
    keep_parts(0, std::move(parts), &parts, &label);  // every part, its points from the labels
  }
  // The joined small parts' triangles and frame points go to the part they joined.
  std::vector<Part> merged;
  std::vector<char> unused(num_parts), merged_unused;
  const std::vector<int> new_id = unite_parts(&into, &parts, &unused, &merged, &merged_unused);
  for (int& l : label) l = l >= 0 ? new_id[l] : -1;
  keep_parts(least, std::move(merged), &parts, &label);
  list_unassigned(result);
}

// Told K, the ordered residual kernel's grouping (ordered_residuals.h), global, where merging
// pieces greedily cannot undo an early merge across two bodies, and refined by k-subspaces over
// every part, not only the nearby ones (step 2e): the grouping under the affine model, a
// candidate beside the merged ones under the planar model. Its hypotheses are affine subspaces
// of a few neighbouring points, of dimension kRankedDim: under an affine camera a rigid body
// spans three and a hinged pair of them five or six, but two hinged planar links span four, so
// under the planar model it has to explain the points better than the merged groupings do.
// False, leaving `result` as it was, when a group ends with fewer points than an affine fit
// needs. Every point has a part.
bool ranked_parts(const Trajectories& tracks, const Triangulation& tri, const FilterResult& filter, int told,
                  Complex origin, PartsResult* result, int threads) {
  const int n = tracks.num_points();
  if (n <= kRankedNeighbours || told > kRankedPoints) return false;
  const std::vector<int> sample = decision_frames(tracks.num_frames, kSubspaceFrames);
  Eigen::MatrixXd y(2 * sample.size(), n);
  std::vector<Eigen::Vector2d> at(n);
  for (int i = 0; i < n; ++i) {
    y.col(i) = coordinates(tracks, sample, i, origin);
    at[i] = tracks.at(0, i);
  }
  PartsResult ranked;
  ranked.part_of_point = ranked_grouping(y, at, told, threads);
  keep_parts(least_fit<SubspaceSums>(), std::vector<Part>(told), &ranked.parts, &ranked.part_of_point);
  if (static_cast<int>(ranked.parts.size()) < told) return false;
  // The parts' triangles: the relevant ones whose corners are in one part; its object, the
  // least of theirs (0 without any).
  for (size_t r = 0; r < tri.triangles.size(); ++r) {
    const auto& t = tri.triangles[r];
    const int p = ranked.part_of_point[t[0]];
    if (filter.object[r] < 0 || p < 0 || ranked.part_of_point[t[1]] != p || ranked.part_of_point[t[2]] != p) continue;
    Part& part = ranked.parts[p];
    if (part.triangles.empty() || filter.object[r] < part.object) part.object = filter.object[r];
    part.triangles.push_back(static_cast<int>(r));
  }
  for (Part& part : ranked.parts) part.object = std::max(part.object, 0);
  list_unassigned(&ranked);
  *result = std::move(ranked);
  return true;
}

}  // namespace

const std::vector<std::string>& motion_model_names() {
  static const std::vector<std::string> names = {"planar", "affine"};
  return names;
}

const SettingsTable<MotionOptions>& motion_settings() {
  static const SettingsTable<MotionOptions> table = {
      member_setting("motion_groups", &MotionOptions::enabled, "", {},
                     "Merge parts that one rigid motion explains and assign each point to the "
                     "nearby part whose motion fits it (false: the pyramid's parts, as the paper)"),
      member_setting("merge_scale", &MotionOptions::merge_scale, "x noise", {0, 100, true, false},
                     "Two parts merge while their rigid motions differ by at most this many times "
                     "the measured noise (RMS px)"),
      member_setting("assign_scale", &MotionOptions::assign_scale, "x noise", {0, 100, true, false},
                     "A point farther than this many times the measured noise from every nearby "
                     "part's motion is unassigned"),
      choice_setting("motion_model", &MotionOptions::model, motion_model_names(),
                     "What one body's motion is: planar (a rigid motion in the image plane) or "
                     "affine (a rigid body under an affine camera, which may turn in depth: its "
                     "trajectories span a 3D affine subspace)"),
      member_setting("rigid_frames", &MotionOptions::rigid_frames, "", {},
                     "Part frames from the least-squares rigid motion of the part's points in each "
                     "frame (false: centroid of its triangles' vertices and mean triangle orientation, "
                     "as the paper)"),
  };
  return table;
}

std::string MotionOptions::validate() const { return validate_settings(motion_settings(), *this); }

MotionResult group_by_motion(const Trajectories& tracks, const Triangulation& tri,
                             const FilterResult& filter, const MotionOptions& options,
                             int min_triangles, PartsResult* result, int threads, int told) {
  MotionResult out;
  std::vector<Part>& parts = result->parts;
  if (!options.enabled) return out;
  const int frames = tracks.num_frames;
  const Complex origin = complex_of(tracks.at(0, 0));

  // 0. Seeds (with rigid_frames, which gives them frames): the points in no relevant triangle,
  // joined by the triangulation's rigid edges (Δ(e) below the filter's threshold), make new
  // parts of as few points as the model can fit (least_fit), with no triangles, so that a thin
  // or sparsely tracked link whose triangles all reach across to another body still has a part
  // to be assigned to.
  if (options.rigid_frames) {
    const int least = options.model == MotionModel::kAffine ? least_fit<SubspaceSums>() : least_fit<RigidSums>();
    add_seeds(rigid_edge_sets(tri, filter, result->part_of_point), frames, filter.num_objects, least,
              &result->part_of_point, &parts);
  }
  if (parts.empty()) return out;
  // 0b. Splitting (under the planar model, with rigid_frames), before s is measured on the parts.
  if (options.model == MotionModel::kPlanar && options.rigid_frames) {
    split_parts(tracks, tri, options.merge_scale, origin, result, threads);
  }

  // The noise scale s: the median residual of the labelled points under their own part's fit,
  // with a floor far below any tracker's noise, so that exact data still has a scale.
  const double floor = 1e-9 * (1 + abs(origin));
  // Told more parts than the rounds find (step 2c), they run again from the pyramid's parts on
  // half the scale, up to kFinerScales times: points the coarser scale let one motion explain
  // are turned away and re-seeded, and merging down to the told number picks the parts. When no
  // scale finds enough, the one that found the most (the coarsest of those) stands.
  constexpr int kFinerScales = 12;
  const PartsResult given = told > 0 ? *result : PartsResult();
  MotionOptions scaled = options;  // at the scale that found the parts, which step 2c keeps
  // The rounds from the pyramid's parts and their fits, at out.noise.
  auto rounds = [&](auto fits) {
    PartsResult best;
    MotionOptions best_scaled = scaled;
    int best_found = -1, best_merges = 0;
    for (int finer = 0;; ++finer) {
      const bool last = told == 0 || finer == kFinerScales;
      out.merges = merge_and_assign(tracks, tri, filter, scaled, min_triangles, 0, last ? std::move(fits) : fits,
                                    out.noise, origin, result, threads);
      const int found = static_cast<int>(result->parts.size());
      if (told == 0 || found >= told) break;
      if (found > best_found) {
        best_found = found;
        best_merges = out.merges;
        best = *result;
        best_scaled = scaled;
      }
      if (last) {
        *result = std::move(best);
        out.merges = best_merges;
        scaled = best_scaled;
        break;
      }
      *result = given;
      scaled.merge_scale /= 2;
      scaled.assign_scale /= 2;
    }
  };
  auto affine_fits = [&] {
    return fit_parts<SubspaceSums>(tracks, *result, decision_frames(frames, kSubspaceFrames), origin, threads);
  };
  auto planar_fits = [&] {
    return fit_parts<RigidSums>(tracks, *result, decision_frames(frames, kDecisionFrames), origin, threads);
  };
  auto affine_able = [&](const PartsResult& r) {
    for (const Part& part : r.parts) {
      if (static_cast<int>(part.points.size()) < least_fit<SubspaceSums>()) return false;
    }
    return true;
  };
  auto find = [&](auto fits) {
    rounds(std::move(fits));
    // 2c under the affine model whenever every part has the points its fit needs: told K, which
    // K groups of the parts explain the points best is the question, and under an affine camera
    // a rigid body that turns in depth is one subspace, where no planar rigid motion explains it
    // (Hopkins: the pieces of one turning checkerboard). A planar part of fewer points (a sparse
    // link) has no affine fit, and the planar model decides.
    if (told > 0) {
      out.merges += affine_able(*result)
                        ? merge_and_assign(tracks, tri, filter, scaled, min_triangles, told, affine_fits(), out.noise,
                                           origin, result, threads)
                        : merge_and_assign(tracks, tri, filter, scaled, min_triangles, told, planar_fits(), out.noise,
                                           origin, result, threads);
    }
  };
  // Told K, the merging is greedy: it merges the pair that adds least to the residual, and an
  // early merge across two bodies is not undone. So it runs from the scales s · 2^(k/2), k in
  // [−kToldStarts, kToldStarts] (each from the pyramid's parts: rounds, then step 2c), and the
  // grouping that explains the points best stands: of those with the most parts and the fewest
  // points left out, the least penalised residual under the affine model (penalised_residual),
  // among those whose every part it can fit, else the least total residual under the planar one
  // (sparse parts). The default scale goes first and keeps ties. s and the pyramid's parts' fits
  // are the same for every start. With rigid_frames, the ordered residual kernel's grouping
  // (global, ranked_parts) is one more candidate, judged as they are, but held to what the
  // merged ones reach: it has K parts and leaves no point out, which the merging of a sparse
  // scene may not (a link too sparse for a part is no reason to take another grouping), and it
  // stands only where the merged ones are judged under the affine model (it is an affine
  // grouping; where a part is too sparse for an affine fit, the planar residual decides among
  // the merged ones). Under the planar model two hinged planar links span one subspace of
  // dimension 4 and the kernel's grouping can mix them, but then a merged grouping explains the
  // points better; where bodies turn in depth the merging can mix them, and the kernel's
  // grouping, explaining the points better, stands.
  constexpr int kToldStarts = 4;
  struct Candidate {
    PartsResult parts;
    MotionResult out;
    int unassigned = 0;
    bool affine = false;
    double planar = 0, affine_residual = 0;
  };
  auto planar_total = [&] {
    std::vector<RigidSums> sums;
    std::vector<double> residual;
    sum_parts(tracks, parts, decision_frames(frames, kDecisionFrames), origin, threads, &sums, &residual);
    return std::accumulate(residual.begin(), residual.end(), 0.0);
  };
  auto affine_total = [&] {
    std::vector<SubspaceSums> sums;
    sum_parts(tracks, parts, decision_frames(frames, kSubspaceFrames), origin, threads, &sums, nullptr);
    double sum = 0;
    for (const SubspaceSums& s : sums) sum += penalised_residual(s, out.noise * out.noise / 2);
    return sum;
  };
  std::vector<Candidate> candidates;
  std::vector<char> joined;  // the points step 2f joined (not told)
  auto stage = [&](auto fits) {  // of the pyramid's parts
    out.noise = std::max(object_noise(*result, trimmed_own(tracks, *result, fits, origin, threads), filter.num_objects, min_triangles), floor);
    if (told == 0) {
      const std::vector<Part> pyramid = result->parts;
      find(std::move(fits));
      const SubspaceSetting subspaces(tracks, tri, out.noise);
      restore_parts(pyramid, subspaces, options.rigid_frames, result);
      out.merges += merge_by_subspace(tracks, tri, out.noise, origin, result, threads);
      assign_by_subspace(tracks, subspaces, options.rigid_frames ? 2 : 1, origin, result, threads);
      join_by_subspace(tracks, subspaces, options.assign_scale, options.rigid_frames ? 2 : 1, origin, result, &joined,
                       threads);
      return;
    }
    if (options.model == MotionModel::kAffine && options.rigid_frames &&
        ranked_parts(tracks, tri, filter, told, origin, result, threads)) {
      return;
    }
    for (int j = 0; j <= 2 * kToldStarts; ++j) {
      const int k = j % 2 == 1 ? -(j + 1) / 2 : j / 2;  // 0, −1, 1, −2, 2, …
      *result = given;
      scaled = options;
      scaled.merge_scale *= std::pow(2.0, k / 2.0);
      scaled.assign_scale *= std::pow(2.0, k / 2.0);
      find(fits);
      Candidate c;
      c.affine = affine_able(*result);
      c.planar = planar_total();
      if (c.affine) c.affine_residual = affine_total();
      c.unassigned = static_cast<int>(std::count(result->part_of_point.begin(), result->part_of_point.end(), -1));
      c.parts = std::move(*result);
      c.out = out;
      candidates.push_back(std::move(c));
    }
  };
  if (options.model == MotionModel::kAffine) {
    stage(affine_fits());
  } else {
    stage(planar_fits());
  }
  if (!candidates.empty()) {
    size_t most = 0;
    for (const Candidate& c : candidates) most = std::max(most, c.parts.parts.size());
    int fewest = std::numeric_limits<int>::max();
    for (const Candidate& c : candidates) {
      if (c.parts.parts.size() == most) fewest = std::min(fewest, c.unassigned);
    }
    auto eligible = [&](const Candidate& c) { return c.parts.parts.size() == most && c.unassigned == fewest; };
    bool affine = false;
    for (const Candidate& c : candidates) affine = affine || (eligible(c) && c.affine);
    auto cost = [affine](const Candidate& c) { return affine ? c.affine_residual : c.planar; };
    Candidate* best = nullptr;
    for (Candidate& c : candidates) {
      if (eligible(c) && (c.affine || !affine) && (!best || cost(c) < cost(*best))) best = &c;
    }
    // The kernel's grouping (K parts, no point left out) where the merged ones reach as much
    // and are judged under the affine model, when it costs less. (Under the affine model it was
    // tried first, and failed.)
    const bool kernel = options.model == MotionModel::kPlanar && options.rigid_frames && affine &&
                        most == static_cast<size_t>(told) && fewest == 0 &&
                        ranked_parts(tracks, tri, filter, told, origin, result, threads) && affine_able(*result) &&
                        affine_total() < best->affine_residual;
    if (!kernel) {
      *result = std::move(best->parts);
      out = best->out;
    }
    // 2e on the chosen grouping: the told number of parts stands, so a reassignment that would
    // leave one of them too few points is not taken.
    PartsResult chosen = *result;
    assign_by_subspace(tracks, SubspaceSetting(tracks, tri, out.noise), options.rigid_frames ? 2 : 1, origin, result,
                       threads);
    if (parts.size() < chosen.parts.size()) *result = std::move(chosen);
  }

  // 3. Frames: each part's least-squares rigid motion of its own points (which are those within
  // assign_scale · s of it: a point that fits badly is no longer there to drag it), but those
  // that step 2f joined by their subspace, which no rigid motion explained within that. Without
  // rigid_frames, stage 5's frames of the merged parts: the centroid of their triangles'
  // corners (the orientation signals are merged with the triangles).
  const int num_final = static_cast<int>(parts.size());
  if (!options.rigid_frames) {
    for (Part& part : parts) part.centroid = mean_track(tracks, part.frame_points);
    return out;
  }
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_final; ++p) {
    std::vector<int>& framing = parts[p].frame_points;
    framing.clear();
    for (int i : parts[p].points) {
      if (joined.empty() || !joined[i]) framing.push_back(i);
    }
    fit_rigid_frames(tracks, framing, &parts[p]);
  }
  return out;
}

void fit_rigid_frames(const Trajectories& tracks, const std::vector<int>& points, Part* part) {
  const int frames = tracks.num_frames;
  const Complex origin = complex_of(tracks.at(0, 0));
  std::vector<int> all_frames(frames);
  std::iota(all_frames.begin(), all_frames.end(), 0);
  RigidSums sums(frames);
  for (int i : points) sums.add_point(tracks, all_frames, i, origin);
  const Motion m = motion_of(sums);
  part->centroid.resize(frames);
  for (int t = 0; t < frames; ++t) {
    part->centroid[t] = Eigen::Vector2d(m.mean_y[t].re + origin.re, m.mean_y[t].im + origin.im);
  }
  // The angle unwrapped from frame to frame, 0 at frame 0.
  part->orientation.resize(frames);
  double angle = 0;
  Complex previous(1, 0);
  for (int t = 0; t < frames; ++t) {
    const Complex step = m.rotation[t] * conj(previous);
    angle += std::atan2(step.im, step.re);
    previous = m.rotation[t];
    part->orientation[t] = angle;
  }
}

namespace {

constexpr int kRefitRounds = 3;  // fit_part_frames' and extend_part_frames'

// fit_part_frames' refit (motion.h): `rounds` alternations from the part's frames.
void refit_rigid_frames(const std::vector<TrackRef>& points, int rounds, Part* part) {
  const int frames = static_cast<int>(part->centroid.size());
  std::vector<Complex> local(points.size());
  std::vector<bool> used(points.size(), true);
  // The frames as complex numbers: p_world = origin[t] + rotation[t] · p_part (one cos and sin
  // per frame and round, not per position).
  std::vector<Complex> origin(frames), rotation(frames);
  auto take_frames = [&] {
    for (int t = 0; t < frames; ++t) {
      origin[t] = complex_of(part->centroid[t]);
      rotation[t] = Complex(std::cos(part->orientation[t]), std::sin(part->orientation[t]));
    }
  };
  // A frame where the part has no pose yet (NaN) gets one once 2 tracks with a position in
  // the part are seen there: that is how frames reach beyond the tracks a part was found from.
  std::vector<bool> placed(points.size());  // has a position in the part this round
  auto seen = [&](size_t k, int t) { return points[k].tracks->visible(t, points[k].index); };
  auto image = [&](size_t k, int t) { return complex_of(points[k].tracks->at(t, points[k].index)); };
  auto in_part = [&](size_t k, int t) { return conj(rotation[t]) * (image(k, t) - origin[t]); };
  take_frames();
  for (int round = 0; round < rounds; ++round) {
    for (size_t k = 0; k < points.size(); ++k) {
      Complex sum;
      int n = 0;
      for (int t = 0; t < frames; ++t) {
        if (seen(k, t) && part->posed(t)) sum += in_part(k, t), ++n;
      }
      local[k] = sum / std::max(n, 1);
      placed[k] = n > 0;
    }
    double previous = 0;  // the angle of the last posed frame
    for (int t = 0; t < frames; ++t) {
      if (part->posed(t)) {
        previous = part->orientation[t];
        break;
      }
    }
    for (int t = 0; t < frames; ++t) {
      Complex mean_q, mean_x;
      int n = 0;
      for (size_t k = 0; k < points.size(); ++k) {
        if (!used[k] || !placed[k] || !seen(k, t)) continue;
        mean_q += local[k];
        mean_x += image(k, t);
        ++n;
      }
      Complex cross;
      for (size_t k = 0; n >= 2 && k < points.size(); ++k) {
        if (used[k] && placed[k] && seen(k, t)) cross += conj(local[k] - mean_q / n) * (image(k, t) - mean_x / n);
      }
      if (n < 2 || norm(cross) == 0) {
        if (part->posed(t)) previous = part->orientation[t];
        continue;
      }
      // The angle nearest the previous frame's: frames are unwrapped, as fit_rigid_frames' are.
      double angle = std::atan2(cross.im, cross.re);
      angle += 2 * M_PI * std::round((previous - angle) / (2 * M_PI));
      const Complex turn(std::cos(angle), std::sin(angle));
      const Complex at = mean_x / n - turn * (mean_q / n);
      part->orientation[t] = angle;
      part->centroid[t] = Eigen::Vector2d(at.re, at.im);
      previous = angle;
    }
    take_frames();
    // Robust as stage 5b's fits are: the next round fits the points within twice the median
    // RMS residual under these poses, so that a track that slides along the part's edge (a
    // tracker's window half on the background) does not drag its frames.
    if (round + 1 == rounds) break;
    std::vector<double> e(points.size()), placed_e;
    for (size_t k = 0; k < points.size(); ++k) {
      double sum = 0;
      int n = 0;
      for (int t = 0; t < frames; ++t) {
        if (seen(k, t) && part->posed(t)) sum += norm(in_part(k, t) - local[k]), ++n;
      }
      e[k] = std::sqrt(sum / std::max(n, 1));
      if (placed[k]) placed_e.push_back(e[k]);
    }
    // A track with no position in the part yet stays a candidate for the next round.
    const double limit = 2 * upper_median(placed_e);
    for (size_t k = 0; k < points.size(); ++k) used[k] = !placed[k] || e[k] <= limit;
  }
}

}  // namespace

void fit_part_frames(const std::vector<TrackRef>& points, Part* part) {
  const Trajectories* complete_in = nullptr;
  std::vector<int> complete;
  for (const TrackRef& r : points) {
    if (r.tracks->seen_frames(r.index) != r.tracks->num_frames) continue;
    if (complete_in && complete_in != r.tracks) throw Error("fit_part_frames: complete tracks from two sources");
    complete_in = r.tracks;
    complete.push_back(r.index);
  }
  if (!complete_in) throw Error("fit_part_frames: no track is seen in every frame");
  std::sort(complete.begin(), complete.end());
  fit_rigid_frames(*complete_in, complete, part);
  if (complete.size() < points.size()) refit_rigid_frames(points, kRefitRounds, part);
}

void extend_part_frames(const std::vector<TrackRef>& points, Part* part) {
  refit_rigid_frames(points, kRefitRounds, part);
}

}  // namespace armature
