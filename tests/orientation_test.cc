// Stage 3: accumulated edge orientation, triangle orientation, dissimilarity.
#include "armature/orientation.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace armature {
namespace {

// Point 0 fixed at the origin, point 1 on a circle turning `turns` times over `frames` frames.
Trajectories turning_edge(double turns, int frames, double radius = 50) {
  std::vector<std::vector<Eigen::Vector2d>> p(frames);
  for (int t = 0; t < frames; ++t) {
    const double angle = 2 * M_PI * turns * t / (frames - 1);
    p[t] = {Eigen::Vector2d(10, 20), Eigen::Vector2d(10, 20) + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle))};
  }
  return Trajectories::from_frames(p);
}

TEST(Orientation, AccumulatesPastPiThreeTurnsCcwIsSixPi) {
  const Eigen::VectorXd o = edge_orientation(turning_edge(3, 301), 0, 1);
  EXPECT_EQ(o[0], 0.0);
  EXPECT_NEAR(o[300], 6 * M_PI, 1e-9);
  // Monotone: every step turns the same way.
  for (int t = 1; t < 301; ++t) EXPECT_GT(o[t], o[t - 1]);
}

TEST(Orientation, ClockwiseIsNegative) {
  const Eigen::VectorXd o = edge_orientation(turning_edge(-2, 201), 0, 1);
  EXPECT_NEAR(o[200], -4 * M_PI, 1e-9);
}

TEST(Orientation, DoesNotDependOnTheEdgesDirection) {
  const Trajectories tracks = turning_edge(1.3, 90);
  const Eigen::VectorXd ab = edge_orientation(tracks, 0, 1);
  const Eigen::VectorXd ba = edge_orientation(tracks, 1, 0);
  EXPECT_LT((ab - ba).cwiseAbs().maxCoeff(), 1e-12);
}

// The triangulation of points 0, 1, 2: one triangle, edges (0,1), (0,2), (1,2).
Triangulation one_triangle() {
  Triangulation tri;
  tri.triangles = {{0, 1, 2}};
  tri.edges = {{0, 1}, {0, 2}, {1, 2}};
  tri.triangle_edges = {{0, 2, 1}};
  tri.edge_triangles = {{0, -1}, {0, -1}, {0, -1}};
  return tri;
}

TEST(Orientation, RigidTriangleSignalIsItsRotation) {
  const std::vector<Eigen::Vector2d> shape = {{0, 0}, {40, 5}, {12, 30}};
  std::vector<std::vector<Eigen::Vector2d>> p(50);
  for (int t = 0; t < 50; ++t) {
    const Eigen::Rotation2Dd r(0.1 * t - 0.002 * t * t);
    for (const auto& q : shape) p[t].push_back(Eigen::Vector2d(100 + t, 80) + r * q);
  }
  const Trajectories tracks = Trajectories::from_frames(p);
  const Triangulation tri = one_triangle();
  const Signals edges = edge_orientations(tracks, tri);
  const Signals triangles = triangle_orientations(tri, edges);
  for (int t = 0; t < 50; ++t) {
    EXPECT_NEAR(triangles(t, 0), 0.1 * t - 0.002 * t * t, 1e-12) << "frame " << t;
  }
}

TEST(Orientation, TriangleSignalIsTheMeanOfItsEdges) {
  // Three points moving independently: the triangle's signal is the mean of its edges'.
  std::vector<std::vector<Eigen::Vector2d>> p(20);
  for (int t = 0; t < 20; ++t) p[t] = {{0, 0}, {30 + t, 2.0 * t}, {-3.0 * t, 25}};
  const Trajectories tracks = Trajectories::from_frames(p);
  const Triangulation tri = one_triangle();
  const Signals triangles = triangle_orientations(tri, edge_orientations(tracks, tri));
  const Eigen::VectorXd mean = (edge_orientation(tracks, 0, 1) + edge_orientation(tracks, 0, 2) +
                                edge_orientation(tracks, 1, 2)) / 3;
  EXPECT_LT((triangles.col(0) - mean).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Orientation, DissimilarityIsTheLargestAbsoluteDifference) {
  Eigen::VectorXd a(4), b(4);
  a << 0, 1, 2, 3;
  b << 0, 1.5, 1, 3.2;
  EXPECT_DOUBLE_EQ(dissimilarity(a, b), 1.0);
  EXPECT_DOUBLE_EQ(dissimilarity(b, a), 1.0);
  EXPECT_EQ(dissimilarity(a, a), 0.0);
}

}  // namespace
}  // namespace armature
