// Stage 7 — verification and selection of hypotheses (paper Sec. 4.2).
//
// A joint keeps a constant position in the frame of each part it connects. For a hypothesis,
// the joint's image position is computed at every frame t from A's frame and from B's frame:
//     a(t) = m_A(t) + R(O_A(t)) c_A,   b(t) = m_B(t) + R(O_B(t)) c_B,
// and its inaccuracy is μ = max_t ‖a(t) − b(t)‖. A hypothesis is valid iff μ < ε_v; for each pair
// of parts the valid hypothesis of least μ is kept (ties: the earlier (t1, t2)), and pairs with
// none are not connected. The joint's track is (a(t) + b(t)) / 2.
#pragma once

#include "armature/hypotheses.h"
#include "armature/parts.h"
#include "armature/settings.h"

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace armature {

struct VerifyOptions {
  // ε_v, pixels: the largest inaccuracy μ of a valid joint. Paper Table 1: 20 (human),
  // 10 (finger), 20 (synthetic). Range (0, ∞).
  double max_inaccuracy = 20.0;
  // Beyond the paper (false in ExtractOptions::paper()): refine each selected joint over every
  // frame by robust least squares (refine_joint below); the refined joint replaces the
  // hypothesis' when its μ is still below ε_v.
  bool refine = true;

  std::string validate() const;
};

// eps_v, refine_joints.
const SettingsTable<VerifyOptions>& verify_settings();

struct Joint {
  int part_a = 0, part_b = 0;  // part ids, part_a < part_b
  double inaccuracy = 0;       // μ, pixels
  int t1 = 0, t2 = 0;          // the instants of the hypothesis it came from
  Eigen::Vector2d c_part_a, c_part_b;  // the joint in each part's frame, pixels
  // Image position per frame, pixels; find_joints leaves it empty (joint_track computes it).
  std::vector<Eigen::Vector2d> track;
};

// The joint's local positions (c_a, c_b) that minimise Σ_t ρ(‖a(t) − b(t)‖), with
// a(t) = m_A(t) + R(O_A(t)) c_a and b(t) likewise: linear least squares in four unknowns (the
// minimum-norm solution when the system is singular). With iterations > 0, ρ is Huber's loss,
// its scale 1.345 × 1.4826 × the median distance of the current estimate (IRLS from (c_a, c_b),
// that many reweightings), so that frames where a part's frame slips do not drag the joint;
// with 0, plain least squares (the start is not used).
std::pair<Eigen::Vector2d, Eigen::Vector2d> refine_joint(const Part& a, const Part& b,
                                                         const Eigen::Vector2d& c_a,
                                                         const Eigen::Vector2d& c_b, int iterations);

// The joint of local positions (c_a, c_b): its image track (a(t) + b(t)) / 2 into *track (one
// position per frame; none when track is null), and its inaccuracy μ = max_t ‖a(t) − b(t)‖,
// returned.
double joint_track(const Part& a, const Part& b, const Eigen::Vector2d& c_a, const Eigen::Vector2d& c_b,
                   std::vector<Eigen::Vector2d>* track);

// The selected joint j refined over every frame (refine_joint, Huber's loss) when its μ stays
// below ε_v, its μ then from the refined local positions; else j as it was. find_joints does
// this to each joint it selects when verify.refine.
void refine_selected(const std::vector<Part>& parts, const VerifyOptions& verify, Joint& j);

// μ of hypothesis h; stops early and returns a value ≥ give_up_at once μ reaches it.
double inaccuracy(const Part& a, const Part& b, const Hypothesis& h,
                  double give_up_at = std::numeric_limits<double>::infinity());

// Stages 6 and 7, pair by pair: the hypotheses of each pair of parts (pair_hypotheses), and of
// them the valid one of least μ, as a joint; ordered by (part_a, part_b). The joints have no
// tracks: every pair may give one, and of those only the few a model reports need their frames
// (joint_track). Pairs are shared among
// `threads` threads, the result does not depend on it. No pair's hypotheses outlive it; each
// part's rotations are computed once, and each hypothesis is first checked at the window
// boundaries, where a violation rejects it without a pass over every frame (kernels/
// joint_selection.h). tests/support/reference.h has the plain two-stage form it must equal.
std::vector<Joint> find_joints(const std::vector<Part>& parts, int num_frames,
                               const HypothesesOptions& hypotheses, const VerifyOptions& verify,
                               int threads = 1);

}  // namespace armature
