// Stage 5b — merging parts that one rigid motion explains, and assigning points by motion.
#include "armature/motion.h"

#include "armature/disjoint_sets.h"
#include "decision_frames.h"
#include "median.h"
#include "motion_fits.h"
#include "motion_parts.h"
#include "motion_split.h"
#include "motion_subspace.h"
#include "ordered_residuals.h"
#include "subspace.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <type_traits>
#include <utility>
#include <vector>

namespace armature {
namespace {

using namespace stage5b;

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

// Whether two labellings (−1: unassigned) group the points alike, whatever their labels.
bool same_grouping(const std::vector<int>& a, const std::vector<int>& b) {
  std::map<int, int> a_to_b, b_to_a;
  for (size_t i = 0; i < a.size(); ++i) {
    if ((a[i] < 0) != (b[i] < 0)) return false;
    if (a[i] < 0) continue;
    if (a_to_b.emplace(a[i], b[i]).first->second != b[i] || b_to_a.emplace(b[i], a[i]).first->second != a[i]) {
      return false;
    }
  }
  return true;
}

// The merging of step 1 (and 2c) over the candidate pairs `adjacent`. Not told, whether two
// parts are one body is the question: the excess d, a displacement per point, at most `limit`
// (merge_scale · s; with a paired `scale`, d / scale.at(h) at most merge_scale), unless, under
// the planar model, they turn about one joint by more than noise would (hinged, motion_fits.h):
// where tracker noise or an elastic field sets s above a hinge's turn, d alone merges its
// links (random trees at σ 4 px, elastic 1, seed 7: 33.6 % misclassified; 2.7 % with the test).
// Told the number of parts (`keep` > 0), the K parts that explain the points best are: the
// merge that adds the least to the total residual, d² · n_A n_B / (n_A + n_B) per frame (Ward's
// criterion), so that a few stray points do not outweigh a body.
template <class Sums>
int merge_parts(const std::set<std::pair<int, int>>& adjacent, double limit, int keep, std::vector<Sums>* sums,
                std::vector<double>* residual, DisjointSets* merged_into, int threads,
                const MergeScale& scale = MergeScale()) {
  const bool paired = keep == 0 && scale.paired();
  if (paired) limit /= scale.s;
  auto cost = [keep, paired, &scale, limit](const Sums& a, const Sums& b, double ra, double rb) {
    const double d = excess(a, b, ra, rb);
    if (keep > 0) return d * d * a.n * b.n / (a.n + b.n);
    const double test = paired ? d / scale.at(a.n * b.n / (a.n + b.n)) : d;
    if constexpr (std::is_same_v<Sums, RigidSums>) {
      // Only a pair the test would merge needs the hinge's fit.
      if (test <= limit && hinged(a, b, test, limit)) return std::numeric_limits<double>::infinity();
    }
    return test;
  };
  return merge_greedily(adjacent, limit, keep, sums, residual, merged_into, threads, cost,
                        [](const Sums* s) { return s->residual(); });
}

// w², the squared residual that white tracker noise leaves a point under a rigid fit from frame
// 0 (4σ², σ per coordinate), from the third differences in time of the Delaunay edges: a body's
// translation drops out of them and an elastic field smooth in time too. Of an edge's vector,
// white noise gives each coordinate of the third difference the variance 2 · 20 σ², so that the
// median of its squared length is 80 ln 2 · σ²; but the vector keeps the body's rotation, |edge|
// (2 sin(ω/2))³ a frame at ω rad a frame, which on a fast-turning link is more than the noise
// (a Box2D chain's distal links: w 0.78 px without noise). Of an edge's length the rotation
// drops out too, and white noise gives the third difference the variance 20 · 2σ² of the
// difference of its ends' noise along it, so that the median of its square is 40 · 0.455 σ²
// (0.455 the median of χ²₁), when the edge is long beside the noise: a length is a norm, and on
// an edge as short as the noise it varies less (on edges of 3 w, 6σ, it takes 1–2 % off w; on
// edges of σ, much more). Each estimate is too high where its own cause is, never too low, so
// w² is the smaller: of the vectors', and of the lengths' over the edges whose mean length is
// at least 3 times the vectors' w (where at least 64 differences are left). Those of frames
// where both ends are seen. 0 with fewer than four frames.
double white_noise2(const Trajectories& tracks, const Triangulation& tri, int threads) {
  const int frames = tracks.num_frames;
  if (frames < 4) return 0;
  const int num_edges = static_cast<int>(tri.edges.size());
  // At most 64 differences an edge and about 2^18 in all (a median of that many is within a
  // fraction of a percent; dense tracks have 60000 edges), evenly spaced.
  constexpr int kMostDifferences = 1 << 18;
  const int most = std::clamp(kMostDifferences / std::max(num_edges, 1), 4, 64);
  const int step = std::max(1, (frames - 3) / most);
  const int per_edge = (frames - 4) / step + 1;  // differences an edge has at most
  // Per edge, in slots of per_edge: the squared third differences of its vector and its length;
  // its count and mean length. Filled in parallel, read in edge order.
  std::vector<double> by_vector(static_cast<size_t>(num_edges) * per_edge), by_length(by_vector.size());
  std::vector<int> count(num_edges, 0);
  std::vector<double> mean_length(num_edges, 0);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int e = 0; e < num_edges; ++e) {
    const auto [a, b] = tri.edges[e];
    const size_t slot = static_cast<size_t>(e) * per_edge;
    double sum = 0;
    for (int t = 1; t + 2 < frames; t += step) {
      bool seen = true;
      for (int k = t - 1; k <= t + 2; ++k) seen = seen && tracks.visible(k, a) && tracks.visible(k, b);
      if (!seen) continue;
      Eigen::Vector2d edge[4];
      double length[4];
      for (int k = 0; k < 4; ++k) {
        edge[k] = tracks.at(t - 1 + k, b) - tracks.at(t - 1 + k, a);
        length[k] = edge[k].norm();
      }
      const double third = length[3] - 3 * length[2] + 3 * length[1] - length[0];
      by_vector[slot + count[e]] = (edge[3] - 3 * edge[2] + 3 * edge[1] - edge[0]).squaredNorm();
      by_length[slot + count[e]] = third * third;
      ++count[e];
      sum += length[1];
    }
    if (count[e] > 0) mean_length[e] = sum / count[e];
  }
  // The differences in `slots` of the edges `keep` takes, in edge order.
  auto gather = [&](const std::vector<double>& slots, auto keep) {
    std::vector<double> out;
    for (int e = 0; e < num_edges; ++e) {
      const auto first = slots.begin() + static_cast<std::ptrdiff_t>(e) * per_edge;
      if (keep(e)) out.insert(out.end(), first, first + count[e]);
    }
    return out;
  };
  std::vector<double> vector_differences = gather(by_vector, [](int) { return true; });
  if (vector_differences.empty()) return 0;
  const double vectors = 4 * upper_median(std::move(vector_differences)) / (80 * std::log(2.0));
  constexpr double kLongEdge = 3;  // × w
  constexpr double kMedianChi2 = 0.454936;
  std::vector<double> long_edges = gather(by_length, [&](int e) {
    return mean_length[e] * mean_length[e] >= kLongEdge * kLongEdge * vectors;
  });
  if (long_edges.size() < 64) return vectors;
  return std::min(vectors, 4 * upper_median(std::move(long_edges)) / (40 * kMedianChi2));
}

// Per part, whether it holds two of step 0b's pieces of one pyramid's part, kLeastPiece points
// of each or more (`piece`: per point, its part after step 0b or −1, empty without the step;
// `root`: per such part, the pyramid's part). A pyramid's part step 0b left whole is one piece.
std::vector<char> holding_pieces(const PartsResult& r, const std::vector<int>& piece, const std::vector<int>& root) {
  constexpr int kLeastPiece = 4;
  std::vector<char> holds(r.parts.size(), 0);
  if (piece.empty()) return holds;
  for (size_t f = 0; f < r.parts.size(); ++f) {
    std::map<int, int> in_piece;  // points of each piece
    for (int i : r.parts[f].points) {
      if (piece[i] >= 0 && r.part_of_point[i] == static_cast<int>(f)) ++in_piece[piece[i]];
    }
    std::map<int, int> large;  // pieces of kLeastPiece points or more, by pyramid's part
    for (const auto& [q, n] : in_piece) {
      if (n >= kLeastPiece) ++large[root[q]];
    }
    for (const auto& [pyramid_part, n] : large) holds[f] = holds[f] || n >= 2;
  }
  return holds;
}

// The points in no part (label −1) grouped as step 1 merges parts, from one point each: two
// groups that share a triangulation edge merge while one planar rigid motion explains them
// within `limit` (for two points, about the RMS change of their distance). Unlike the rigid
// edges' components, a chain of near-rigid edges across a hinge does not join two links: each
// merge must fit the whole group.
DisjointSets motion_sets(const Trajectories& tracks, const Triangulation& tri, const std::vector<int>& sample,
                         Complex origin, double limit, const MergeScale& scale, const std::vector<int>& label) {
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
  merge_parts(pairs, limit, 0, &sums, &residual, &merged, 1, scale);
  DisjointSets sets(n);
  for (size_t k = 0; k < loose.size(); ++k) sets.unite(loose[merged.find(static_cast<int>(k))], loose[k]);
  return sets;
}

// Rounds of steps 1, 2 and 2b under one model, step 1 at `scale` (and 2b's grouping); returns
// the number of merges. The rounds end when one leaves the parts as it found them, or after
// kRounds, a bound. Told the number of parts (`told` > 0), one round of step 2c instead.
template <class Sums>
int merge_and_assign(const Trajectories& tracks, const Triangulation& tri, const FilterResult& filter,
                     const MotionOptions& options, int min_triangles, int told, Fits<Sums> fits, double noise,
                     Complex origin, PartsResult* result, int threads, const MergeScale& scale = MergeScale()) {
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
                          telling ? told : 0, &sums, &residual, &merged_into, threads, scale);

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
                                    : motion_sets(tracks, tri, sample, origin, options.merge_scale * noise, scale,
                                                  label);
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
  // w², for step 0b's test (with rigid_frames) and step 1b's (not told), both planar.
  const bool planar = options.model == MotionModel::kPlanar;
  const double white2 = planar && (options.rigid_frames || told == 0) ? white_noise2(tracks, tri, threads) : 0;
  out.white = std::sqrt(white2);
  // 0b. Splitting (under the planar model, with rigid_frames), before s is measured on the parts.
  // `piece`: per point, its part after the splitting (−1: none), and `root` per such part, the
  // pyramid's part it is a piece of (for step 1b); both empty without the step.
  std::vector<int> piece, root;
  if (planar && options.rigid_frames) {
    split_parts(tracks, tri, options.merge_scale, white2, origin, result, threads, {}, &root);
    piece = result->part_of_point;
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
  MergeScale merging;               // step 1's test: the first rounds', or step 1b's
  // The rounds from the pyramid's parts and their fits, at out.noise.
  auto rounds = [&](auto fits) {
    PartsResult best;
    MotionOptions best_scaled = scaled;
    int best_found = -1, best_merges = 0;
    for (int finer = 0;; ++finer) {
      const bool last = told == 0 || finer == kFinerScales;
      out.merges = merge_and_assign(tracks, tri, filter, scaled, min_triangles, 0, last ? std::move(fits) : fits,
                                    out.noise, origin, result, threads, merging);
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
  // (global, ranked_parts) is one more candidate, held to what the merged ones reach: it has K
  // parts and leaves no point out, which the merging of a sparse scene may not (a link too
  // sparse for a part is no reason to take another grouping), and it is considered only where
  // the merged ones are judged under the affine model (it is an affine grouping; where a part
  // is too sparse for an affine fit, the planar residual decides among the merged ones). It
  // stands where it explains the points better than the best merged grouping under either
  // model. Under the planar model two hinged planar links span one subspace of dimension 4 and
  // the kernel's grouping can mix them, but then the merged grouping explains the points better
  // under both. Where bodies turn in depth the merging can mix them, and the kernel's grouping
  // then explains the points better under one model or the other (Hopkins: not always under
  // the penalised affine residual, whose dimensions a wrong grouping's mixed parts can use).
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
  // The noise of the parts as they stand, each under its own fit (`fits`, of *result).
  auto parts_noise = [&](const auto& fits) {
    return object_noise(*result, trimmed_own(tracks, *result, fits, origin, threads), filter.num_objects,
                        min_triangles);
  };
  auto stage = [&](auto fits) {  // of the pyramid's parts
    out.noise = std::max(parts_noise(fits), floor);
    if (told == 0) {
      const PartsResult pyramid = *result;
      find(std::move(fits));
      // 1b. The rounds again from the pyramid's parts, step 1 at each pair's scale, with e
      // measured on the parts they found (the links' scale: the pyramid's patches of dense
      // tracks fit away part of an elastic field) and, where the first s was the larger, on that.
      // But a found part that holds two of step 0b's pieces of one pyramid's part
      // (holding_pieces) is measured as step 0b would split it: the rounds merge at
      // merge_scale · s, and two links whose hinge turns by less than that, which step 0b parted
      // at the pair scale, would otherwise set e at the residual of their merged fit, and step
      // 1b would merge them again at it.
      if (planar) {
        const double found = [&] {
          const std::vector<char> judged = holding_pieces(*result, piece, root);
          const bool any = std::find(judged.begin(), judged.end(), 1) != judged.end();
          if (!any) return parts_noise(planar_fits());
          const PartsResult found_parts = *result;
          split_parts(tracks, tri, options.merge_scale, white2, origin, result, threads, judged);
          const double noise = parts_noise(planar_fits());
          *result = found_parts;
          return noise;
        }();
        const double top = std::max(out.noise, found);
        const double w2 = std::min(white2, top * top);
        merging = MergeScale{out.noise, top * top - w2, w2};
        // The same test as the first at every pair (h ≤ n / 4): nothing would change.
        const double most_h = tracks.num_points() / 4.0;
        if (merging.at(most_h) < out.noise) {
          *result = pyramid;
          find(planar_fits());
        }
      }
      const SubspaceSetting subspaces(tracks, tri, out.noise);
      restore_parts(pyramid.parts, subspaces, options.rigid_frames, result);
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
    // and are judged under the affine model, when it costs less under that model or under the
    // planar one: the merging is greedy in the planar residual, so a grouping with less of it is
    // one the merging missed; unless it is that grouping, which stays the merged one (and 2e
    // runs on it). (Under the affine model it was tried first, and failed.)
    const bool kernel = options.model == MotionModel::kPlanar && options.rigid_frames && affine &&
                        most == static_cast<size_t>(told) && fewest == 0 &&
                        ranked_parts(tracks, tri, filter, told, origin, result, threads) && affine_able(*result) &&
                        !same_grouping(result->part_of_point, best->parts.part_of_point) &&
                        (affine_total() < best->affine_residual || planar_total() < best->planar);
    if (!kernel) {
      *result = std::move(best->parts);
      out = best->out;
      // 2e on the merged grouping, whose greedy merges may have left a body's points with
      // another: the told number of parts stands, so a reassignment that would leave one of
      // them too few points is not taken. The kernel's grouping is an assignment of every point
      // already, global where 2e looks at one point at a time, at the planar noise s (on a body
      // turning in depth, far above its points' distances to its subspace).
      PartsResult chosen = *result;
      assign_by_subspace(tracks, SubspaceSetting(tracks, tri, out.noise), options.rigid_frames ? 2 : 1, origin,
                         result, threads);
      if (parts.size() < chosen.parts.size()) *result = std::move(chosen);
    }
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
