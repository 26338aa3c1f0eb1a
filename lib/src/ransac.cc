// Sequential RANSAC of planar rigid motions.
#include "armature/ransac.h"

#include "armature/motion.h"
#include "armature/parts.h"

#include "decision_frames.h"
#include "median.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace armature {
namespace {

// A motion per sampled frame: x(t) ≈ R(t) (x(0) − a(0)) + a(t).
struct Motion {
  std::vector<Eigen::Matrix2d> rotation;
  std::vector<Eigen::Vector2d> anchor;
  Eigen::Vector2d anchor0;
};

Motion two_point_motion(const Trajectories& tracks, const std::vector<int>& frames, int a, int b) {
  Motion m;
  m.anchor0 = tracks.at(0, a);
  const Eigen::Vector2d d0 = tracks.at(0, b) - tracks.at(0, a);
  for (int t : frames) {
    const Eigen::Vector2d d = tracks.at(t, b) - tracks.at(t, a);
    const double angle = std::atan2(d0.x() * d.y() - d0.y() * d.x(), d0.dot(d));
    m.rotation.push_back(Eigen::Rotation2Dd(angle).toRotationMatrix());
    m.anchor.push_back(tracks.at(t, a));
  }
  return m;
}

Motion fitted_motion(const Trajectories& tracks, const std::vector<int>& frames, const std::vector<int>& points) {
  Part part;
  fit_rigid_frames(tracks, points, &part);
  Motion m;
  m.anchor0 = part.centroid[0];
  for (int t : frames) {
    m.rotation.push_back(Eigen::Rotation2Dd(part.orientation[t] - part.orientation[0]).toRotationMatrix());
    m.anchor.push_back(part.centroid[t]);
  }
  return m;
}

double residual(const Trajectories& tracks, const std::vector<int>& frames, const Motion& m, int i) {
  const Eigen::Vector2d x0 = tracks.at(0, i) - m.anchor0;
  double sum = 0;
  for (size_t k = 0; k < frames.size(); ++k) sum += (m.rotation[k] * x0 + m.anchor[k] - tracks.at(frames[k], i)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(frames.size()));
}

double local_noise(const Trajectories& tracks, const std::vector<int>& frames, int neighbours) {
  const int n = tracks.num_points();
  const int k = std::min(neighbours, n - 1);
  std::vector<double> e(n);
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> by_distance;
    for (int j = 0; j < n; ++j) by_distance.push_back({(tracks.at(0, j) - tracks.at(0, i)).squaredNorm(), j});
    std::partial_sort(by_distance.begin(), by_distance.begin() + k + 1, by_distance.end());
    std::vector<int> points;
    for (int q = 0; q <= k; ++q) points.push_back(by_distance[q].second);
    std::sort(points.begin(), points.end());
    const double size = static_cast<double>(points.size());
    e[i] = residual(tracks, frames, fitted_motion(tracks, frames, points), i) * std::sqrt(2 * size / (2 * size - 3));
  }
  return upper_median(std::move(e));
}

}  // namespace

std::vector<int> ransac_labels(const Trajectories& tracks, int groups, const RansacOptions& o) {
  const int n = tracks.num_points();
  if (groups < 0 || groups > n) {
    throw Error("ransac: groups must be in [0, " + std::to_string(n) + "] (0: not told), not " + std::to_string(groups));
  }
  const std::vector<int> frames = decision_frames(tracks.num_frames);
  const double limit = o.threshold_scale * std::max(local_noise(tracks, frames, o.neighbours), 1e-9);
  std::mt19937_64 engine(o.seed);
  std::vector<int> label(n, -1), pool(n);
  std::iota(pool.begin(), pool.end(), 0);
  std::vector<Motion> motions;
  while (pool.size() >= 2 && (groups == 0 || static_cast<int>(motions.size()) < groups)) {
    std::vector<int> best;
    for (int it = 0; it < o.iterations; ++it) {
      const int a = pool[engine() % pool.size()], b = pool[engine() % pool.size()];
      if (a == b || (tracks.at(0, a) - tracks.at(0, b)).squaredNorm() == 0) continue;
      const Motion m = two_point_motion(tracks, frames, a, b);
      std::vector<int> inliers;
      for (int i : pool) {
        if (residual(tracks, frames, m, i) <= limit) inliers.push_back(i);
      }
      if (inliers.size() > best.size()) best = std::move(inliers);
    }
    if (groups == 0 && static_cast<int>(best.size()) < o.min_inliers) break;
    if (best.size() < 2) break;
    const Motion m = fitted_motion(tracks, frames, best);
    std::vector<int> left;
    for (int i : pool) {
      if (residual(tracks, frames, m, i) <= limit) {
        label[i] = static_cast<int>(motions.size());
      } else {
        left.push_back(i);
      }
    }
    if (left.size() == pool.size()) break;  // the refit kept none: nothing more to find
    motions.push_back(m);
    pool.swap(left);
  }
  if (groups > 0 && !motions.empty()) {  // told: every point has a group
    for (int i : pool) {
      double least = std::numeric_limits<double>::infinity();
      for (size_t g = 0; g < motions.size(); ++g) {
        const double e = residual(tracks, frames, motions[g], i);
        if (e < least) {
          least = e;
          label[i] = static_cast<int>(g);
        }
      }
    }
  }
  return label;
}

}  // namespace armature
