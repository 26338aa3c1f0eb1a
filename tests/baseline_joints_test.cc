// The paper's triangle baseline (Fig. 4): joints at the vertex of two rigid edges.
#include "armature/baseline_joints.h"
#include "armature/motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armature {
namespace {

// Two bodies hinged at the origin: body 0 (the hinge point and two points to its left) stands
// still, body 1 (two points to its right) turns about the origin by up to 1.5 rad. Every
// triangle of the hinge point, a left and a right point keeps both edges at the hinge and
// stretches the third, so the hinge point is the baseline's one point of articulation.
TEST(BaselineJoints, TheVertexOfTwoRigidEdgesIsAJointOfTheOtherVerticesParts) {
  const int frames = 30;
  const std::vector<Eigen::Vector2d> at0 = {{0, 0}, {-50, 10}, {-60, -12}, {50, 6}, {62, -11}};
  const std::vector<int> body = {0, 0, 0, 1, 1};
  std::vector<std::vector<Eigen::Vector2d>> at(frames);
  for (int t = 0; t < frames; ++t) {
    const Eigen::Rotation2Dd turn(1.5 * t / (frames - 1));
    for (size_t i = 0; i < at0.size(); ++i) at[t].push_back(body[i] ? turn * at0[i] + Eigen::Vector2d(200, 200)
                                                                     : at0[i] + Eigen::Vector2d(200, 200));
  }
  const Trajectories tracks = Trajectories::from_frames(at);
  const Triangulation tri = triangulate(first_frame(tracks));
  const FilterResult filter = filter_triangles(tracks, tri, FilterOptions{});
  std::vector<Part> parts(2);
  for (int p = 0; p < 2; ++p) {
    for (int i = 0; i < 5; ++i) {
      if (body[i] == p) parts[p].points.push_back(i);
    }
    fit_rigid_frames(tracks, parts[p].points, &parts[p]);
  }
  const std::vector<Joint> joints = triangle_joints(tracks, tri, filter, parts, body);
  ASSERT_EQ(joints.size(), 1u);  // one per (pair, vertex), however many triangles meet there
  const Joint& j = joints[0];
  EXPECT_EQ(j.part_a, 0);
  EXPECT_EQ(j.part_b, 1);
  ASSERT_EQ(j.track.size(), static_cast<size_t>(frames));
  for (int t = 0; t < frames; ++t) EXPECT_EQ(j.track[t], tracks.at(t, 0)) << t;  // the vertex's own track
  EXPECT_LT(j.inaccuracy, 1e-9);  // the hinge is fixed in both bodies
  EXPECT_LT((parts[1].to_world(frames - 1, j.c_part_b) - tracks.at(frames - 1, 0)).norm(), 1e-9);
  // The same triangles with every point on one body: no joint.
  EXPECT_TRUE(triangle_joints(tracks, tri, filter, parts, std::vector<int>(5, 0)).empty());
  // Points in no part give none either.
  EXPECT_TRUE(triangle_joints(tracks, tri, filter, parts, {0, 0, 0, -1, -1}).empty());
}

}  // namespace
}  // namespace armature
