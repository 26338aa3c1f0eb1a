// Stage 1: Delaunay triangulation of frame 0.
#include "armature/triangulate.h"

#include "armature/synth/analytic.h"
#include "armature/synth/random.h"

#include <gtest/gtest.h>

#include <set>

namespace armature {
namespace {

double signed_area2(const std::vector<Eigen::Vector2d>& p, const std::array<int, 3>& t) {
  const Eigen::Vector2d u = p[t[1]] - p[t[0]], v = p[t[2]] - p[t[0]];
  return u.x() * v.y() - u.y() * v.x();
}

TEST(Triangulate, SquareWithCentreGivesFourTriangles) {
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {100, 0}, {100, 100}, {0, 100}, {50, 50}};
  const Triangulation tri = triangulate(p);
  ASSERT_EQ(tri.num_triangles(), 4);
  EXPECT_EQ(tri.num_edges(), 8);
  for (const auto& t : tri.triangles) {
    EXPECT_NE(std::find(t.begin(), t.end(), 4), t.end()) << "every triangle touches the centre";
  }
}

std::vector<Eigen::Vector2d> random_points(int n, uint32_t seed) {
  synth::Random random(seed, 1);
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(640 * random.uniform(), 480 * random.uniform());
  return p;
}

TEST(Triangulate, RandomPointsGiveAValidDelaunayTriangulation) {
  const auto p = random_points(300, 5);
  const Triangulation tri = triangulate(p);
  ASSERT_GT(tri.num_triangles(), 500);
  for (int r = 0; r < tri.num_triangles(); ++r) {
    const auto& t = tri.triangles[r];
    // Counter-clockwise, smallest index first.
    EXPECT_GT(signed_area2(p, t), 0);
    EXPECT_LT(t[0], t[1]);
    EXPECT_LT(t[0], t[2]);
    // Empty circumcircle: no other point strictly inside (with a tolerance for float rounding).
    const Eigen::Vector2d a = p[t[0]], b = p[t[1]], c = p[t[2]];
    const double d = 2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
    const Eigen::Vector2d centre(
        (a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) + c.squaredNorm() * (a.y() - b.y())) / d,
        (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) + c.squaredNorm() * (b.x() - a.x())) / d);
    const double radius = (a - centre).norm();
    for (int i = 0; i < static_cast<int>(p.size()); ++i) {
      if (i == t[0] || i == t[1] || i == t[2]) continue;
      EXPECT_GT((p[i] - centre).norm(), radius - 1e-3) << "point " << i << " in circumcircle of " << r;
    }
  }
}

TEST(Triangulate, IncidenceTablesAgree) {
  const auto p = random_points(120, 9);
  const Triangulation tri = triangulate(p);
  std::set<std::array<int, 2>> unique_edges(tri.edges.begin(), tri.edges.end());
  EXPECT_EQ(unique_edges.size(), tri.edges.size());
  EXPECT_TRUE(std::is_sorted(tri.edges.begin(), tri.edges.end()));
  std::vector<int> uses(tri.num_edges(), 0);
  for (int r = 0; r < tri.num_triangles(); ++r) {
    for (int k = 0; k < 3; ++k) {
      const int e = tri.triangle_edges[r][k];
      const auto& t = tri.triangles[r];
      const int a = t[k], b = t[(k + 1) % 3];
      EXPECT_EQ(tri.edges[e], (std::array<int, 2>{std::min(a, b), std::max(a, b)}));
      EXPECT_TRUE(tri.edge_triangles[e][0] == r || tri.edge_triangles[e][1] == r);
      ++uses[e];
    }
  }
  for (int e = 0; e < tri.num_edges(); ++e) {
    EXPECT_GE(uses[e], 1);
    EXPECT_LE(uses[e], 2);
    EXPECT_EQ(uses[e], (tri.edge_triangles[e][0] >= 0) + (tri.edge_triangles[e][1] >= 0));
  }
  // Euler for a triangulated disk: V − E + F = 1 (F counts triangles only).
  std::set<int> used;
  for (const auto& t : tri.triangles) used.insert(t.begin(), t.end());
  EXPECT_EQ(static_cast<int>(used.size()) - tri.num_edges() + tri.num_triangles(), 1);
}

TEST(Triangulate, WorksWithNegativeAndLargeCoordinates) {
  const std::vector<Eigen::Vector2d> p = {{-5000.5, -3000}, {-4000, -3000}, {-4500, -2000.25}, {-4400, -2600}};
  EXPECT_EQ(triangulate(p).num_triangles(), 3);
}

void expect_error(const std::vector<Eigen::Vector2d>& p, const std::string& needle) {
  try {
    triangulate(p);
    FAIL() << "expected an error containing '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Triangulate, RejectsDegenerateInput) {
  expect_error({{0, 0}, {1, 1}}, "at least 3 points");
  expect_error({{0, 0}, {1, 1}, {2, 2}, {10, 10}}, "collinear");
  expect_error({{0, 0}, {10, 0}, {0, 10}, {10, 0}}, "coincide");
  expect_error({{0, 0}, {10, 0}, {0, std::nan("")}}, "non-finite");
  expect_error({{0, 0}, {10, 0}, {0, 1e9}}, "out of range");
}

}  // namespace
}  // namespace armature
