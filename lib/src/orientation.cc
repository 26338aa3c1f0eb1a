// Stage 3 — accumulated edge orientation O_e(t), triangle orientation O_r(t), Δ(r1, r2).
#include "armature/orientation.h"

#include "kernels/triangle_signals.h"
#include "kernels/turns.h"

namespace armature {

Eigen::VectorXd edge_orientation(const Trajectories& tracks, int a, int b) {
  Eigen::VectorXd o(tracks.num_frames);
  o[0] = 0;
  kernels::turns(tracks.track(a)->data(), tracks.track(b)->data(), 1, tracks.num_frames, o.data() + 1);
  for (int t = 1; t < tracks.num_frames; ++t) o[t] += o[t - 1];
  return o;
}

TriangleSignals triangle_orientations(const Trajectories& tracks, const Triangulation& tri,
                                      const std::vector<int>& triangles,
                                      const std::vector<std::array<int, 2>>& pairs, int threads) {
  const int n = static_cast<int>(triangles.size());
  for (const auto& [c1, c2] : pairs) {
    if (c1 < 0 || c2 < 0 || c1 >= n || c2 >= n) {
      throw Error("triangle_orientations: pair (" + std::to_string(c1) + ", " + std::to_string(c2) +
                  ") is not of two of the " + std::to_string(n) + " columns");
    }
  }
  return kernels::blocked_triangle_signals(tracks, tri, triangles, pairs, threads);
}

double dissimilarity(const Eigen::Ref<const Eigen::VectorXd>& s1,
                     const Eigen::Ref<const Eigen::VectorXd>& s2) {
  return kernels::max_abs_difference(s1.data(), s2.data(), static_cast<int>(s1.size()));
}

}  // namespace armature
