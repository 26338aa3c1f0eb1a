// Stage 8: the minimum-μ spanning forest, rooted and directed.
#include "armature/tree.h"

#include <gtest/gtest.h>

namespace armature {
namespace {

std::vector<Part> parts_with_triangles(const std::vector<int>& counts) {
  std::vector<Part> parts(counts.size());
  for (size_t p = 0; p < counts.size(); ++p) parts[p].triangles.assign(counts[p], 0);
  return parts;
}

Joint joint(int a, int b, double mu) {
  Joint j;
  j.part_a = a;
  j.part_b = b;
  j.inaccuracy = mu;
  return j;
}

TEST(Tree, DropsTheLeastAccurateJointOfACycle) {
  const auto parts = parts_with_triangles({5, 9, 3, 4});
  const std::vector<Joint> joints = {joint(0, 1, 1.0), joint(0, 2, 3.0), joint(1, 2, 2.0)};
  const KinematicTree tree = kinematic_tree(parts, joints);
  // Rooted at part 1 (most triangles); part 3 has no joint and is a tree of its own.
  EXPECT_EQ(tree.roots, (std::vector<int>{1, 3}));
  ASSERT_EQ(tree.edges.size(), 2u);
  EXPECT_EQ(tree.edges[0], (std::array<int, 2>{1, 0}));
  EXPECT_EQ(tree.edges[1], (std::array<int, 2>{1, 2}));
  EXPECT_EQ(tree.joint_of_edge, (std::vector<int>{0, 2}));
}

TEST(Tree, ChainIsDirectedAwayFromTheRoot) {
  const auto parts = parts_with_triangles({2, 2, 8, 2, 2});
  const std::vector<Joint> joints = {joint(0, 1, 0.5), joint(1, 2, 0.5), joint(2, 3, 0.5),
                                     joint(3, 4, 0.5)};
  const KinematicTree tree = kinematic_tree(parts, joints);
  EXPECT_EQ(tree.roots, (std::vector<int>{2}));
  const std::vector<std::array<int, 2>> expected = {{2, 1}, {2, 3}, {1, 0}, {3, 4}};
  EXPECT_EQ(tree.edges, expected);
}

TEST(Tree, NoJointsNoEdges) {
  const KinematicTree tree = kinematic_tree(parts_with_triangles({1, 1}), {});
  EXPECT_TRUE(tree.edges.empty());
  EXPECT_EQ(tree.roots, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace armature
