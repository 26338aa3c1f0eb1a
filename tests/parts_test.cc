// Stage 5: parts, point labels and part frames.
#include "armature/parts.h"

#include "armature/synth/analytic.h"
#include "reference.h"

#include <gtest/gtest.h>

namespace armature {
namespace {

int triangle_id(const Triangulation& tri, std::array<int, 3> t) {
  const auto it = std::find(tri.triangles.begin(), tri.triangles.end(), t);
  EXPECT_NE(it, tri.triangles.end());
  return static_cast<int>(it - tri.triangles.begin());
}

// A fan of three triangles around point 0 (which lies on the hull edge 4–1).
struct Fan {
  Trajectories tracks;
  Triangulation tri;
  FilterResult filter;
  Pyramid pyramid;
};

PartsOptions keep_every_part() {
  PartsOptions o;
  o.min_triangles = 1;
  return o;
}

Fan make_fan(const std::vector<std::vector<int>>& part_triangles) {
  Fan fan;
  const std::vector<Eigen::Vector2d> p0 = {{0, 0}, {100, 0}, {50, 80}, {-50, 80}, {-100, 0}};
  std::vector<std::vector<Eigen::Vector2d>> frames;
  for (int t = 0; t < 4; ++t) {
    frames.push_back(p0);
    for (auto& p : frames.back()) p += Eigen::Vector2d(3.0 * t, -2.0 * t);
  }
  fan.tracks = Trajectories::from_frames(frames);
  fan.tri = triangulate(p0);
  EXPECT_EQ(fan.tri.num_triangles(), 3);
  const int ids[3] = {triangle_id(fan.tri, {0, 1, 2}), triangle_id(fan.tri, {0, 2, 3}),
                      triangle_id(fan.tri, {0, 3, 4})};
  fan.filter.relevant.assign(3, true);
  fan.filter.object.assign(3, 0);
  fan.filter.num_objects = 1;
  PyramidLevel top;
  top.signals.resize(4, static_cast<Eigen::Index>(part_triangles.size()));
  for (const auto& members : part_triangles) {
    PyramidVertex v;
    for (int m : members) v.receptive_field.push_back(ids[m]);
    std::sort(v.receptive_field.begin(), v.receptive_field.end());
    top.signals.col(top.vertices.size()) = Eigen::VectorXd::LinSpaced(4, 0, 0.3);
    top.vertices.push_back(v);
  }
  fan.pyramid.levels.push_back(top);
  return fan;
}

TEST(Parts, SharedPointGoesToThePartWithMoreTrianglesThereTiesToTheLowerId) {
  // Part 0 = {012}, part 1 = {023, 034}.
  const Fan fan = make_fan({{0}, {1, 2}});
  const PartsResult parts = extract_parts(fan.tracks, fan.tri, fan.filter, fan.pyramid, keep_every_part());
  ASSERT_EQ(parts.parts.size(), 2u);
  EXPECT_EQ(parts.part_of_point, (std::vector<int>{1, 0, 0, 1, 1}));
  EXPECT_EQ(parts.parts[0].points, (std::vector<int>{1, 2}));
  EXPECT_EQ(parts.parts[1].points, (std::vector<int>{0, 3, 4}));
  EXPECT_TRUE(parts.unassigned.empty());
  // Frames use every triangle vertex, labelled elsewhere or not.
  EXPECT_EQ(parts.parts[0].frame_points, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(parts.parts[1].frame_points, (std::vector<int>{0, 2, 3, 4}));
}

TEST(Parts, PointsInNoRelevantTriangleAreUnassigned) {
  const Fan fan = make_fan({{0}});  // only the first triangle is a part
  const PartsResult parts = extract_parts(fan.tracks, fan.tri, fan.filter, fan.pyramid, keep_every_part());
  EXPECT_EQ(parts.unassigned, (std::vector<int>{3, 4}));
  EXPECT_EQ(parts.part_of_point[3], -1);
}

TEST(Parts, PartsBelowTheLeastSizeAreDropped) {
  const Fan fan = make_fan({{0}, {1, 2}});
  PartsOptions options;
  options.min_triangles = 2;
  const PartsResult parts = extract_parts(fan.tracks, fan.tri, fan.filter, fan.pyramid, options);
  ASSERT_EQ(parts.parts.size(), 1u);
  EXPECT_EQ(parts.parts[0].triangles.size(), 2u);
  EXPECT_EQ(parts.unassigned, (std::vector<int>{1}));
  EXPECT_EQ(parts.part_of_point, (std::vector<int>{0, -1, 0, 0, 0}));
  options.min_triangles = 0;
  EXPECT_NE(options.validate().find("min_triangles: must be in [1, 1000]"), std::string::npos);
}

TEST(Parts, FrameHasCentroidOriginAndSignalAngle) {
  const Fan fan = make_fan({{0, 1, 2}});
  const PartsResult parts = extract_parts(fan.tracks, fan.tri, fan.filter, fan.pyramid, keep_every_part());
  const Part& part = parts.parts[0];
  for (int t = 0; t < 4; ++t) {
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int i = 0; i < 5; ++i) centroid += fan.tracks.at(t, i) / 5;
    EXPECT_LT((part.centroid[t] - centroid).norm(), 1e-12);
    EXPECT_LT((part.to_world(t, Eigen::Vector2d::Zero()) - centroid).norm(), 1e-12);
    // The x-axis points at angle O_P(t).
    const Eigen::Vector2d x_axis = part.to_world(t, Eigen::Vector2d(1, 0)) - centroid;
    EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), 0.1 * t, 1e-12);
    const Eigen::Vector2d p(12.5, -7);
    EXPECT_LT((part.to_part(t, part.to_world(t, p)) - p).norm(), 1e-12);
  }
}

TEST(Parts, ChainPartsHoldOneLinkEach) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(3));
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  const FilterResult filter = filter_triangles(scene.tracks, tri, {});
  const Pyramid pyramid = build_pyramid(reference::base_of(scene.tracks, tri, filter), PyramidOptions{});
  const PartsResult parts = extract_parts(scene.tracks, tri, filter, pyramid, PartsOptions{});
  ASSERT_EQ(parts.parts.size(), 3u);
  for (const Part& part : parts.parts) {
    for (int i : part.frame_points) {
      EXPECT_EQ(scene.part_of_point[i], scene.part_of_point[part.frame_points[0]]);
    }
    for (int r : part.triangles) EXPECT_EQ(filter.object[r], part.object);
  }
}

}  // namespace
}  // namespace armature
