// Stages 6 and 7 — the hypotheses of each pair of parts, their inaccuracy μ, the best valid one.
#include "armature/verify.h"

#include "kernels/joint_selection.h"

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
  };
  return table;
}

std::string VerifyOptions::validate() const { return validate_settings(verify_settings(), *this); }

double inaccuracy(const Part& a, const Part& b, const Hypothesis& h, double give_up_at) {
  double mu = 0;
  const int frames = static_cast<int>(a.centroid.size());
  for (int t = 0; t < frames && mu < give_up_at; ++t) {
    mu = std::max(mu, (a.to_world(t, h.c_part_a) - b.to_world(t, h.c_part_b)).norm());
  }
  return mu;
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
  return joints;
}

}  // namespace armature
