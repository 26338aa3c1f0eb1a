// Stage 6 — joint hypotheses from Eq. 2 at pairs of window boundaries.
#include "armature/hypotheses.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace armature {

const SettingsTable<HypothesesOptions>& hypotheses_settings() {
  static const SettingsTable<HypothesesOptions> table = {
      member_setting("eps_a", &HypothesesOptions::min_rotation, "rad", {0, M_PI, true, true},
                     "eps_a: least relative rotation of two parts between t1 and t2 for a joint "
                     "hypothesis"),
      member_setting("windows", &HypothesesOptions::num_windows, "", {1, 10000},
                     "W: equal time windows; their W+1 boundaries are the instants t1 < t2"),
  };
  return table;
}

std::string HypothesesOptions::validate() const {
  return validate_settings(hypotheses_settings(), *this);
}

std::vector<int> window_boundaries(int num_frames, int num_windows) {
  std::vector<int> out;
  for (int j = 0; j <= num_windows; ++j) {
    const int t = static_cast<int>(
        std::lround(static_cast<double>(j) * (num_frames - 1) / num_windows));
    if (out.empty() || out.back() != t) out.push_back(t);
  }
  return out;
}

std::optional<Eigen::Vector2d> solve_joint(const Part& a, const Part& b, int t1, int t2,
                                           double min_rotation) {
  const double theta_a = a.orientation[t2] - a.orientation[t1];
  const double theta_b = b.orientation[t2] - b.orientation[t1];
  const double relative = theta_b - theta_a;
  const double wrapped = std::remainder(relative, 2 * M_PI);
  if (!(std::abs(relative) > min_rotation && std::abs(wrapped) > min_rotation)) return {};
  const Eigen::Matrix2d r_a = Eigen::Rotation2Dd(theta_a).toRotationMatrix();
  const Eigen::Matrix2d r_b = Eigen::Rotation2Dd(theta_b).toRotationMatrix();
  const Eigen::Vector2d rhs = (a.centroid[t2] - r_a * a.centroid[t1]) -
                              (b.centroid[t2] - r_b * b.centroid[t1]);
  // R_B − R_A = [[p, −q], [q, p]]; its inverse is [[p, q], [−q, p]] / (p² + q²).
  const double p = r_b(0, 0) - r_a(0, 0), q = r_b(1, 0) - r_a(1, 0);
  return Eigen::Vector2d(p * rhs.x() + q * rhs.y(), -q * rhs.x() + p * rhs.y()) / (p * p + q * q);
}

std::vector<std::pair<int, int>> part_pairs(int num_parts) {
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < num_parts; ++a) {
    for (int b = a + 1; b < num_parts; ++b) pairs.push_back({a, b});
  }
  return pairs;
}

std::vector<Hypothesis> pair_hypotheses(const std::vector<Part>& parts, int a, int b,
                                        const std::vector<int>& instants, double min_rotation) {
  std::vector<Hypothesis> out;
  for (size_t j1 = 0; j1 < instants.size(); ++j1) {
    for (size_t j2 = j1 + 1; j2 < instants.size(); ++j2) {
      const int t1 = instants[j1], t2 = instants[j2];
      const auto c = solve_joint(parts[a], parts[b], t1, t2, min_rotation);
      if (c) out.push_back({a, b, t1, t2, *c, parts[a].to_part(t1, *c), parts[b].to_part(t1, *c)});
    }
  }
  return out;
}

}  // namespace armature
