// Stage 3 — orientation variation signals (paper Sec. 3, "Detect points on the same rigid part").
//
// For an edge e directed from its lower to its higher point index,
//     O_e(0) = 0,   O_e(t) = O_e(t−1) + θ_e(t),
// θ_e(t) the signed angle (atan2 of cross and dot product) from e's direction at t−1 to its
// direction at t. O_e is accumulated, never wrapped: three full CCW turns end at +6π.
// A triangle's signal is the mean of its three edges': O_r(t) = (O_e1 + O_e2 + O_e3)(t) / 3, and
// the dissimilarity of two triangles is Δ(r1, r2) = max_t |O_r1(t) − O_r2(t)|.
//
// Computed as O_r(t) = O_r(t−1) + (θ_e1 + θ_e2 + θ_e3)(t) / 3 (the same sum in another order),
// straight from the tracks of the triangle's corners. θ is computed by a branch-free atan2 that
// vectorises (octant reduction to |z| ≤ tan(π/8), a degree-21 odd polynomial): within 2 ε
// relative of std::atan2 (tests/orientation_test.cc), which it falls back to for 0/0.
#pragma once

#include "armature/triangulate.h"
#include "armature/types.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace armature {

// Signals are stored one per column, one row per frame (F × count), radians.
using Signals = Eigen::MatrixXd;

// O_e(t) of the directed segment from point a to point b.
Eigen::VectorXd edge_orientation(const Trajectories& tracks, int a, int b);

struct TriangleSignals {
  Signals signals;                    // F × K: O_r of each triangle, radians
  std::vector<double> dissimilarity;  // Δ of each of the pairs asked for, in their order, radians
};

// O_r(t) of the triangles tri.triangles[triangles[k]], k = 0..K−1, and Δ of each of `pairs` (of
// columns 0..K−1): the same values as dissimilarity() of the finished columns, taken while the
// signals are still in cache. Shared among `threads` threads; the result does not depend on
// their number. Throws Error on a pair that is not of two columns.
TriangleSignals triangle_orientations(const Trajectories& tracks, const Triangulation& tri,
                                      const std::vector<int>& triangles,
                                      const std::vector<std::array<int, 2>>& pairs = {},
                                      int threads = 1);

// Δ(r1, r2) = max_t |s1(t) − s2(t)|, radians.
double dissimilarity(const Eigen::Ref<const Eigen::VectorXd>& s1,
                     const Eigen::Ref<const Eigen::VectorXd>& s2);

}  // namespace armature
