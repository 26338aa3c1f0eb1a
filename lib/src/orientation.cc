// Stage 3 — accumulated edge orientation O_e(t), triangle orientation O_r(t), Δ(r1, r2).
#include "armature/orientation.h"

#include <cmath>

namespace armature {

namespace {

// Writes O_e(0..F−1) of the segment from trajectory a to trajectory b into o.
void accumulate_orientation(const Eigen::Vector2d* a, const Eigen::Vector2d* b, int frames, double* o) {
  o[0] = 0;
  Eigen::Vector2d prev = b[0] - a[0];
  for (int t = 1; t < frames; ++t) {
    const Eigen::Vector2d cur = b[t] - a[t];
    const double cross = prev.x() * cur.y() - prev.y() * cur.x();
    o[t] = o[t - 1] + std::atan2(cross, prev.dot(cur));
    prev = cur;
  }
}

}  // namespace

Eigen::VectorXd edge_orientation(const Trajectories& tracks, int a, int b) {
  Eigen::VectorXd o(tracks.num_frames);
  accumulate_orientation(tracks.track(a), tracks.track(b), tracks.num_frames, o.data());
  return o;
}

Signals edge_orientations(const Trajectories& tracks, const Triangulation& tri, int threads) {
  Signals out(tracks.num_frames, tri.num_edges());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int e = 0; e < tri.num_edges(); ++e) {
    accumulate_orientation(tracks.track(tri.edges[e][0]), tracks.track(tri.edges[e][1]),
                           tracks.num_frames, out.col(e).data());
  }
  return out;
}

Signals triangle_orientations(const Triangulation& tri, const Signals& edge_signals, int threads) {
  Signals out(edge_signals.rows(), tri.num_triangles());
#pragma omp parallel for num_threads(threads) schedule(static)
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
