// Stage 5b, steps 2d–2f (motion_subspace.h).
#include "motion_subspace.h"

#include "armature/disjoint_sets.h"
#include "decision_frames.h"
#include "median.h"
#include "motion_parts.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

namespace armature::stage5b {
namespace {

// A part's subspace sums and the dimension of its fit (step 2d).
struct DimensionedSums {
  SubspaceSums sums;
  int dim = 0;  // of its fit
  void add(const DimensionedSums& o) {
    sums.add(o.sums);
    dim = std::max(dim, o.dim);
  }
};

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

}  // namespace

SubspaceSetting::SubspaceSetting(const Trajectories& tracks, const Triangulation& tri, double noise)
    : sample(decision_frames(tracks.num_frames, kSubspaceFrames)),
      neighbours(point_neighbours(tri, tracks.num_points())),
      fitted_least(static_cast<size_t>(least_fit<SubspaceSums>())),
      variance(noise * noise / 2) {}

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

}  // namespace armature::stage5b
