// Stage 5b, step 0b (motion.h): the pyramid's parts that two rigid motions explain apart are
// split before the noise scale is measured on them.
#include "motion_split.h"

#include "decision_frames.h"
#include "median.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace armature::stage5b {
namespace {

// The local noise: the median over the triangles of the residual of their three points under
// their own rigid fit at the frames `sample` (RMS per point and frame, corrected for the fit's
// freedom), pixels. The smallest rigid pieces see the tracker's noise whatever the bodies'
// sizes: few triangles span a hinge, while a pyramid's part can span several links.
double local_noise(const Trajectories& tracks, const Triangulation& tri, const std::vector<int>& sample,
                   Complex origin, int threads) {
  const int num_triangles = tri.num_triangles();
  std::vector<double> e(num_triangles);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int r = 0; r < num_triangles; ++r) {
    RigidSums sums(sample.size());
    for (int i : tri.triangles[r]) sums.add_point(tracks, sample, i, origin);
    e[r] = std::sqrt(std::max(0.0, sums.residual()) / (3.0 * static_cast<double>(sample.size()))) * freedom(sums);
  }
  return e.empty() ? 0 : upper_median(std::move(e));
}

// The best division of `points` between two rigid motions: from the cuts of their frame-0
// positions across their principal axis at its quartiles and median, each point goes to the
// motion that explains it better and both are refitted, until no point moves (at most 12
// times, at the frames `search`); of the three, the division of least total residual at the
// frames `sample`. `side` is per point of `points` (1: the second motion), d the two motions'
// excess (step 1) and `spread` the larger of the two halves' median residuals under their own
// fits (corrected for the fits' freedom), both at `sample`. Empty `side` when no division leaves
// each half kLeastHalf points. Also, of the three cuts as they are, before any point moves, the
// one whose halves' excess `cut_d` is the most beside white noise's √(1.5 / h) w, with its
// h = n_A n_B / (n_A + n_B): moving each point to the motion that fits it better picks, under
// noise alone, the division whose motions differ most, and its d is not white noise's.
// `hinged`: the halves turn about one joint by more than noise would where d ≤ merge_scale ·
// spread reads them as one body (motion_fits.h), at `sample`.
struct Division {
  std::vector<char> side;
  double d = 0, spread = 0;
  double cut_d = 0, cut_h = 0;
  bool hinged = false;
};
Division divide_in_two(const Trajectories& tracks, const std::vector<int>& search, const std::vector<int>& sample,
                       Complex origin, const std::vector<int>& points, double merge_scale) {
  constexpr int kLeastHalf = 4;
  constexpr int kReassignments = 12;
  const size_t n = points.size();
  auto sums_of = [&](const std::vector<char>& side, char which, const std::vector<int>& frames) {
    RigidSums sums(frames.size());
    for (size_t k = 0; k < n; ++k) {
      if (side[k] == which) sums.add_point(tracks, frames, points[k], origin);
    }
    return sums;
  };
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i : points) mean += tracks.at(0, i);
  mean /= static_cast<double>(n);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int i : points) scatter += (tracks.at(0, i) - mean) * (tracks.at(0, i) - mean).transpose();
  const Eigen::Vector2d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(1);
  std::vector<double> along(n);
  for (size_t k = 0; k < n; ++k) along[k] = axis.dot(tracks.at(0, points[k]) - mean);
  std::vector<double> sorted = along;
  std::sort(sorted.begin(), sorted.end());
  Division best;
  double least = std::numeric_limits<double>::infinity();
  for (double quantile : {0.25, 0.5, 0.75}) {
    const double cut = sorted[static_cast<size_t>(quantile * static_cast<double>(n - 1))];
    std::vector<char> side(n);
    for (size_t k = 0; k < n; ++k) side[k] = along[k] > cut;
    {  // the cut itself, before any point moves
      const RigidSums a = sums_of(side, 0, sample), b = sums_of(side, 1, sample);
      if (a.n >= kLeastHalf && b.n >= kLeastHalf) {
        const double d = excess(a, b, a.residual(), b.residual()), h = a.n * b.n / (a.n + b.n);
        if (d * d * h > best.cut_d * best.cut_d * best.cut_h) best.cut_d = d, best.cut_h = h;
      }
    }
    RigidSums a = sums_of(side, 0, search), b = sums_of(side, 1, search);
    for (int pass = 0; pass < kReassignments && a.n >= kLeastHalf && b.n >= kLeastHalf; ++pass) {
      const Motion ma = motion_of(a), mb = motion_of(b);
      bool moved = false;
      for (size_t k = 0; k < n; ++k) {
        const char to = point_residual(tracks, search, points[k], mb, origin) <
                        point_residual(tracks, search, points[k], ma, origin);
        moved = moved || to != side[k];
        side[k] = to;
      }
      if (!moved) break;
      a = sums_of(side, 0, search);
      b = sums_of(side, 1, search);
    }
    if (a.n < kLeastHalf || b.n < kLeastHalf) continue;
    a = sums_of(side, 0, sample);
    b = sums_of(side, 1, sample);
    const double ra = a.residual(), rb = b.residual();
    if (ra + rb >= least) continue;
    least = ra + rb;
    std::vector<int> in_a, in_b;
    for (size_t k = 0; k < n; ++k) (side[k] ? in_b : in_a).push_back(points[k]);
    best.side = std::move(side);
    best.d = excess(a, b, ra, rb);
    best.spread = std::max(median_residual(tracks, sample, in_a, motion_of(a), origin) * freedom(a),
                           median_residual(tracks, sample, in_b, motion_of(b), origin) * freedom(b));
    // Only a division the excess alone would not split needs the hinge's fit.
    best.hinged = best.d <= merge_scale * best.spread && hinged(a, b, best.d, merge_scale * best.spread);
  }
  return best;
}

// The median over `points` of their residual under the points' affine subspace (RMS per frame,
// corrected for the fit's freedom), pixels; infinite when they are too few to leave it any.
double affine_spread(const Trajectories& tracks, const std::vector<int>& points, Complex origin) {
  const std::vector<int> sample = decision_frames(tracks.num_frames, kSubspaceFrames);
  SubspaceSums sums(sample.size());
  for (int i : points) sums.add_point(tracks, sample, i, origin);
  if (freedom(sums) == 0) return std::numeric_limits<double>::infinity();
  return median_residual(tracks, sample, points, motion_of(sums), origin) * freedom(sums);
}

// The scale of the split test for a division's cut: step 1b's pair scale (motion.h) at the
// cut's h, with e² and w² measured on the halves (the larger half's spread² = e² + w²), so that
// two rigid links whose hinge turns by less than the part's noise, but by more than white noise
// moves two pieces of one body apart, part.
double split_scale(const Division& v, double white2) {
  const double w2 = std::min(white2, v.spread * v.spread);
  return MergeScale{v.spread, v.spread * v.spread - w2, w2}.at(v.cut_h);
}

}  // namespace

// The divisions are searched at kSubspaceFrames frames, as is the local noise, and judged at
// kDecisionFrames, as merges are.
int split_parts(const Trajectories& tracks, const Triangulation& tri, double merge_scale, double white2, Complex origin,
                PartsResult* result, int threads, const std::vector<char>& judged, std::vector<int>* root) {
  std::vector<Part>& parts = result->parts;
  if (root) {
    root->resize(parts.size());
    std::iota(root->begin(), root->end(), 0);
  }
  const std::vector<int> sample = decision_frames(tracks.num_frames, kDecisionFrames);
  const std::vector<int> search = decision_frames(tracks.num_frames, kSubspaceFrames);
  const double local = local_noise(tracks, tri, search, origin, threads);
  if (!(local > 0)) return 0;  // exact data: no scale to judge by
  std::vector<int>& label = result->part_of_point;
  int splits = 0;
  // In waves: every part of the wave is judged (in parallel), then those split, in id order,
  // give their two halves to the next wave.
  std::vector<int> wave;
  for (int p = 0; p < static_cast<int>(parts.size()); ++p) {
    if (judged.empty() || judged[p]) wave.push_back(p);
  }
  while (!wave.empty()) {
    const int size = static_cast<int>(wave.size());
    std::vector<std::vector<int>> points(size);
    std::vector<Division> divisions(size);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int w = 0; w < size; ++w) {
      const int p = wave[w];
      for (int i : parts[p].points) {
        if (label[i] == p) points[w].push_back(i);
      }
      if (points[w].size() < 8) continue;
      Division division = divide_in_two(tracks, search, sample, origin, points[w], merge_scale);
      if (division.side.empty() || division.spread > merge_scale * local ||
          (division.d <= merge_scale * division.spread &&
           division.cut_d <= merge_scale * split_scale(division, white2) && !division.hinged) ||
          affine_spread(tracks, points[w], origin) < local / 2) {
        continue;
      }
      divisions[w] = std::move(division);
    }
    std::vector<int> next;
    for (int w = 0; w < size; ++w) {
      if (divisions[w].side.empty()) continue;
      const int p = wave[w];
      ++splits;
      Part half;
      half.object = parts[p].object;
      half.orientation = parts[p].orientation;
      std::vector<char> moved(label.size(), 0);
      std::vector<int> kept;
      for (size_t k = 0; k < points[w].size(); ++k) {
        if (divisions[w].side[k]) {
          half.points.push_back(points[w][k]);
          moved[points[w][k]] = 1;
        } else {
          kept.push_back(points[w][k]);
        }
      }
      std::vector<int> kept_triangles;
      for (int r : parts[p].triangles) {
        const auto& corners = tri.triangles[r];
        const bool inside = moved[corners[0]] && moved[corners[1]] && moved[corners[2]];
        (inside ? half.triangles : kept_triangles).push_back(r);
      }
      parts[p].triangles = std::move(kept_triangles);
      parts[p].points = kept;
      parts[p].frame_points = std::move(kept);
      half.frame_points = half.points;
      const int id = static_cast<int>(parts.size());
      for (int i : half.points) label[i] = id;
      if (root) root->push_back((*root)[p]);
      parts.push_back(std::move(half));
      next.push_back(p);
      next.push_back(id);
    }
    wave = std::move(next);
  }
  return splits;
}

}  // namespace armature::stage5b
