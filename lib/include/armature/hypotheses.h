// Stage 6 — hypotheses for points of articulation (paper Sec. 4.1, Eq. 1–2).
//
// Two articulated parts A and B move between instants t1 < t2 as
//     p' = R_i (p − c) + c + o,    R_i = R_A for points of A, R_B for points of B     (Eq. 1–2)
// with one joint c (at t1) and one offset o. Taking each part's centroid m as reference point
// and its rotation from the orientation signal, θ_A = O_A(t2) − O_A(t1) (likewise θ_B), the
// system reduces to the 2 × 2 linear system
//     (R_B − R_A) c = (m_A(t2) − R_A m_A(t1)) − (m_B(t2) − R_B m_B(t1)),
// whose matrix is a scaled rotation with determinant 2 − 2 cos(θ_B − θ_A): it is singular when
// the parts turn alike. A hypothesis is therefore made only where |θ_A − θ_B| > ε_a (the paper's
// test) and, so that a relative turn near 2π is not solved either, where the relative turn
// wrapped to (−π, π] also exceeds ε_a.
//
// Instants: the W + 1 boundaries t_j = round(j (F − 1) / W), j = 0..W, of W equal windows, and
// every pair t1 < t2 of them (one window alone often turns too little).
#pragma once

#include "armature/parts.h"
#include "armature/settings.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace armature {

struct HypothesesOptions {
  // ε_a, radians: the least relative rotation of two parts between t1 and t2 for a hypothesis.
  // Paper Table 1: 0.4. Range (0, π).
  double min_rotation = 0.4;
  // W, the number of equal time windows whose boundaries are the candidate instants. Paper: 20.
  // Range [1, 10000].
  int num_windows = 20;

  std::string validate() const;
};

// eps_a, windows.
const SettingsTable<HypothesesOptions>& hypotheses_settings();

struct Hypothesis {
  int part_a = 0, part_b = 0;  // part ids, part_a < part_b
  int t1 = 0, t2 = 0;          // frames, t1 < t2
  Eigen::Vector2d c_world_t1;  // the joint in the image at t1, pixels
  Eigen::Vector2d c_part_a;    // the joint in A's frame, pixels
  Eigen::Vector2d c_part_b;    // the joint in B's frame, pixels
};

// The distinct window boundaries, ascending.
std::vector<int> window_boundaries(int num_frames, int num_windows);

// Solves Eq. 2 for parts a, b between t1 and t2; empty where the relative rotation is at most
// min_rotation (see above).
std::optional<Eigen::Vector2d> solve_joint(const Part& a, const Part& b, int t1, int t2,
                                           double min_rotation);

// Every pair (a, b), a < b, of `num_parts` parts, in order.
std::vector<std::pair<int, int>> part_pairs(int num_parts);

// The hypotheses of parts a < b at every pair of `instants`, ordered by (t1, t2).
std::vector<Hypothesis> pair_hypotheses(const std::vector<Part>& parts, int a, int b,
                                        const std::vector<int>& instants, double min_rotation);

}  // namespace armature
