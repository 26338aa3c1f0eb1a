// Stages 6 and 7 — the hypotheses of each pair of parts, their inaccuracy μ, the best valid one.
#include "armature/verify.h"

#include "kernels/joint_selection.h"
#include "median.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <optional>

namespace armature {

const SettingsTable<VerifyOptions>& verify_settings() {
  static const SettingsTable<VerifyOptions> table = {
      member_setting("eps_v", &VerifyOptions::max_inaccuracy, "px", {0, INFINITY, true, true},
                     "eps_v: a joint is valid iff its two part-frame positions stay closer than "
                     "this in every frame"),
      member_setting("refine_joints", &VerifyOptions::refine, "", {},
                     "Refine each joint by robust least squares over every frame (false: the "
                     "hypothesis' joint, as the paper)"),
  };
  return table;
}

std::string VerifyOptions::validate() const { return validate_settings(verify_settings(), *this); }

namespace {

// Per frame, the 2 × 4 matrix [R_A(t), −R_B(t)] of the joint's linear system: a(t) − b(t) =
// J(t) (c_a, c_b) + m_A(t) − m_B(t).
std::vector<Eigen::Matrix<double, 2, 4>> joint_jacobians(const Part& a, const Part& b) {
  std::vector<Eigen::Matrix<double, 2, 4>> out(a.centroid.size());
  for (size_t t = 0; t < out.size(); ++t) {
    out[t] << Eigen::Rotation2Dd(a.orientation[t]).toRotationMatrix(),
        -Eigen::Rotation2Dd(b.orientation[t]).toRotationMatrix();
  }
  return out;
}

}  // namespace

std::pair<Eigen::Vector2d, Eigen::Vector2d> refine_joint(const Part& a, const Part& b,
                                                         const Eigen::Vector2d& c_a,
                                                         const Eigen::Vector2d& c_b, int iterations) {
  const int frames = static_cast<int>(a.centroid.size());
  Eigen::Vector4d c;
  c << c_a, c_b;
  const std::vector<Eigen::Matrix<double, 2, 4>> jacobian = joint_jacobians(a, b);
  // Only the frames where both parts have a pose count (every frame, but for parts found from
  // tracks complete over only some).
  std::vector<int> both;
  for (int t = 0; t < frames; ++t) {
    if (a.posed(t) && b.posed(t)) both.push_back(t);
  }
  std::vector<double> weight(frames, 1.0), r(both.size());
  for (int pass = 0; pass <= iterations; ++pass) {
    if (pass > 0) {
      // Huber weights from the current estimate's distances.
      for (size_t k = 0; k < both.size(); ++k) {
        const int t = both[k];
        r[k] = (jacobian[t] * c + a.centroid[t] - b.centroid[t]).norm();
      }
      const double k = 1.345 * 1.4826 * upper_median(r);
      if (!(k > 0)) break;  // an exact fit: nothing to reweight
      for (size_t q = 0; q < both.size(); ++q) weight[both[q]] = r[q] <= k ? 1.0 : k / r[q];
    }
    // Normal equations of [R_A(t), −R_B(t)] c = m_B(t) − m_A(t), weighted.
    Eigen::Matrix4d n = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    for (int t : both) {
      const Eigen::Matrix<double, 2, 4>& j = jacobian[t];
      n += weight[t] * j.transpose() * j;
      rhs += weight[t] * j.transpose() * (b.centroid[t] - a.centroid[t]);
    }
    c = n.completeOrthogonalDecomposition().solve(rhs);
  }
  return {c.head<2>(), c.tail<2>()};
}

double joint_track(const Part& a, const Part& b, const Eigen::Vector2d& c_a, const Eigen::Vector2d& c_b,
                   std::vector<Eigen::Vector2d>* track) {
  double mu = 0;
  const size_t frames = a.centroid.size();
  if (track) track->resize(frames);
  for (size_t t = 0; t < frames; ++t) {
    const Eigen::Vector2d pa = a.to_world(t, c_a), pb = b.to_world(t, c_b);
    if (track) (*track)[t] = (pa + pb) / 2;  // NaN where a part has no pose
    if (a.posed(t) && b.posed(t)) mu = std::max(mu, (pa - pb).norm());
  }
  return mu;
}

double inaccuracy(const Part& a, const Part& b, const Hypothesis& h, double give_up_at) {
  double mu = 0;
  const int frames = static_cast<int>(a.centroid.size());
  for (int t = 0; t < frames && mu < give_up_at; ++t) {
    mu = std::max(mu, (a.to_world(t, h.c_part_a) - b.to_world(t, h.c_part_b)).norm());
  }
  return mu;
}

void refine_selected(const std::vector<Part>& parts, const VerifyOptions& verify, Joint& j) {
  constexpr int kReweightings = 5;
  const Part& a = parts[j.part_a];
  const Part& b = parts[j.part_b];
  const auto [c_a, c_b] = refine_joint(a, b, j.c_part_a, j.c_part_b, kReweightings);
  const double mu = joint_track(a, b, c_a, c_b, nullptr);
  if (!(mu < verify.max_inaccuracy)) return;
  j.c_part_a = c_a;
  j.c_part_b = c_b;
  j.inaccuracy = mu;
}

std::vector<Joint> find_joints(const std::vector<Part>& parts, int num_frames,
                               const HypothesesOptions& hypotheses, const VerifyOptions& verify,
                               int threads) {
  const std::vector<kernels::PartRotations> rotations = kernels::rotations_of(parts, threads);
  const std::vector<int> instants = window_boundaries(num_frames, hypotheses.num_windows);
  const std::vector<std::pair<int, int>> pairs = part_pairs(static_cast<int>(parts.size()));
  std::vector<std::optional<Joint>> chosen(pairs.size());
  const int num_pairs = static_cast<int>(pairs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int k = 0; k < num_pairs; ++k) {
    const auto [ia, ib] = pairs[k];
    const std::vector<Hypothesis> h = pair_hypotheses(parts, ia, ib, instants, hypotheses.min_rotation);
    chosen[k] = kernels::select_joint(parts[ia], rotations[ia], parts[ib], rotations[ib], h.data(),
                                      h.data() + h.size(), instants, verify.max_inaccuracy);
  }
  std::vector<Joint> joints;
  for (auto& j : chosen) {
    if (j) joints.push_back(std::move(*j));
  }
  if (verify.refine) {
    const int num_joints = static_cast<int>(joints.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int k = 0; k < num_joints; ++k) refine_selected(parts, verify, joints[k]);
  }
  return joints;
}

}  // namespace armature
