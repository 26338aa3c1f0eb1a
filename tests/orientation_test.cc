// Stage 3: accumulated edge orientation, triangle orientation, dissimilarity.
#include "armature/orientation.h"
#include "armature/synth/analytic.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>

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
  const Signals triangles = triangle_orientations(tracks, one_triangle(), {0}).signals;
  for (int t = 0; t < 50; ++t) {
    EXPECT_NEAR(triangles(t, 0), 0.1 * t - 0.002 * t * t, 1e-12) << "frame " << t;
  }
}

TEST(Orientation, TriangleSignalIsTheMeanOfItsEdges) {
  // Three points moving independently: the triangle's signal is the mean of its edges'.
  std::vector<std::vector<Eigen::Vector2d>> p(20);
  for (int t = 0; t < 20; ++t) p[t] = {{0, 0}, {30 + t, 2.0 * t}, {-3.0 * t, 25}};
  const Trajectories tracks = Trajectories::from_frames(p);
  const Signals triangles = triangle_orientations(tracks, one_triangle(), {0}).signals;
  const Eigen::VectorXd mean = (edge_orientation(tracks, 0, 1) + edge_orientation(tracks, 0, 2) +
                                edge_orientation(tracks, 1, 2)) / 3;
  // The triangle sums its edges' turns before accumulating them: the same sum in another order.
  EXPECT_LT((triangles.col(0) - mean).cwiseAbs().maxCoeff(), 1e-14);
}

// A turn between two frames agrees with std::atan2 of cross and dot product to 2 ε relative (about
// 2 ulp), in every octant, on both sides of the reduction at 22.5°, and for a segment of length
// zero (0/0, which the fast path leaves to std::atan2).
TEST(Orientation, TurnsAgreeWithAtan2) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), length(0.5, 80), coordinate(-500, 500);
  std::vector<double> turns;
  for (double small : {0.0, 1e-9, 0.3926990816987241, 0.39269908169872414, 0.3926990816987242}) {
    turns.push_back(small);
    turns.push_back(-small);
  }
  for (int k = 0; k < 20000; ++k) turns.push_back(k % 2 ? angle(random) : angle(random) / 8);
  int wide = 0;
  double worst = 0;
  for (double turn : turns) {
    const Eigen::Vector2d a(coordinate(random), coordinate(random));
    const double start = angle(random);
    const Eigen::Vector2d u0 = length(random) * Eigen::Vector2d(std::cos(start), std::sin(start));
    const Eigen::Vector2d u1 =
        length(random) * Eigen::Vector2d(std::cos(start + turn), std::sin(start + turn));
    const Trajectories tracks = Trajectories::from_frames({{a, a + u0}, {a, a + u1}});
    const Eigen::Vector2d v0 = tracks.at(0, 1) - tracks.at(0, 0), v1 = tracks.at(1, 1) - tracks.at(1, 0);
    const double expected = std::atan2(v0.x() * v1.y() - v0.y() * v1.x(), v0.dot(v1));
    const double got = edge_orientation(tracks, 0, 1)[1];
    worst = std::max(worst, std::abs(got - expected) / (std::numeric_limits<double>::epsilon() * std::abs(expected)));
    wide += std::abs(turn) > M_PI / 8;
  }
  EXPECT_LE(worst, 2.0);  // measured 1.25
  EXPECT_GT(wide, 5000);  // both paths were taken
  // A segment of length zero in a frame turns by 0, as std::atan2(0, 0) says.
  const Trajectories still = Trajectories::from_frames({{{1, 1}, {4, 5}}, {{2, 2}, {2, 2}}, {{0, 0}, {3, 4}}});
  const Eigen::VectorXd o = edge_orientation(still, 0, 1);
  EXPECT_EQ(o[1], 0.0);
  EXPECT_EQ(o[2], 0.0);
}

// The Δ of column pairs taken tile by tile while the signals are made is the dissimilarity of the
// finished columns, bit for bit, at any thread count (pairs within one thread's share of the
// triangles and across shares alike); the signals do not depend on the thread count either.
TEST(Orientation, PairDissimilaritiesAreThoseOfTheFinishedSignals) {
  // A sparse chain (one block of triangles) and a dense one: more than two blocks of 512, with
  // pairs across blocks, whose Δ comes from the finished columns.
  for (double spacing : {12.0, 4.0}) {
    synth::ChainSceneOptions o;
    o.links = 3;
    o.spacing = spacing;
    o.frames = 301;  // tiles of 64 frames and a partial one
    o.sigma = 0.5;
    const synth::Scene scene = synth::make_chain(o);
    const Triangulation tri = triangulate(first_frame(scene.tracks));
    if (spacing < 5) {
      ASSERT_GT(tri.num_triangles(), 1100);
    }
    std::vector<int> every(tri.num_triangles());
    std::iota(every.begin(), every.end(), 0);
    std::vector<std::array<int, 2>> pairs;
    for (const auto& owners : tri.edge_triangles) {
      if (owners[1] >= 0) pairs.push_back({owners[0], owners[1]});
    }
    ASSERT_GT(pairs.size(), 100u);
    const Signals one = triangle_orientations(scene.tracks, tri, every, {}, 1).signals;
    for (int threads : {1, 2, 3}) {
      const TriangleSignals result = triangle_orientations(scene.tracks, tri, every, pairs, threads);
      const Signals& signals = result.signals;
      const std::vector<double>& delta = result.dissimilarity;
      ASSERT_EQ(delta.size(), pairs.size());
      EXPECT_TRUE(signals == one) << threads << " threads, spacing " << spacing;
      for (size_t k = 0; k < pairs.size(); ++k) {
        ASSERT_EQ(delta[k], dissimilarity(signals.col(pairs[k][0]), signals.col(pairs[k][1])))
            << "pair " << k << ", " << threads << " threads, spacing " << spacing;
      }
    }
  }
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
