// Stage 3 — accumulated edge orientation O_e(t), triangle orientation O_r(t), Δ(r1, r2).
#include "armature/orientation.h"

#include <cmath>

namespace armature {

Eigen::VectorXd edge_orientation(const Trajectories& tracks, int a, int b) {
  Eigen::VectorXd o(tracks.num_frames);
  o[0] = 0;
  Eigen::Vector2d prev = tracks.at(0, b) - tracks.at(0, a);
  for (int t = 1; t < tracks.num_frames; ++t) {
    const Eigen::Vector2d cur = tracks.at(t, b) - tracks.at(t, a);
    const double cross = prev.x() * cur.y() - prev.y() * cur.x();
    o[t] = o[t - 1] + std::atan2(cross, prev.dot(cur));
    prev = cur;
  }
  return o;
}

Signals edge_orientations(const Trajectories& tracks, const Triangulation& tri) {
  Signals out(tracks.num_frames, tri.num_edges());
  for (int e = 0; e < tri.num_edges(); ++e) {
    out.col(e) = edge_orientation(tracks, tri.edges[e][0], tri.edges[e][1]);
  }
  return out;
}

Signals triangle_orientations(const Triangulation& tri, const Signals& edge_signals) {
  Signals out(edge_signals.rows(), tri.num_triangles());
  for (int r = 0; r < tri.num_triangles(); ++r) {
    const auto& e = tri.triangle_edges[r];
    out.col(r) = (edge_signals.col(e[0]) + edge_signals.col(e[1]) + edge_signals.col(e[2])) / 3.0;
  }
  return out;
}

double dissimilarity(const Eigen::Ref<const Eigen::VectorXd>& s1,
                     const Eigen::Ref<const Eigen::VectorXd>& s2) {
  return (s1 - s2).cwiseAbs().maxCoeff();
}

}  // namespace armature
