// The SSC peer and the model of a given partition.
#include "armature/extract.h"
#include "armature/ssc.h"

#include "armature/synth/analytic.h"
#include "armature/synth/random.h"

#include "partition.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace armature {
namespace {

// Three rigid 3D clouds under an orthographic camera, each turning and drifting its own way: the
// trajectories of each lie exactly in a 3D affine subspace, as SSC assumes.
Trajectories three_bodies(std::vector<int>* truth) {
  const int frames = 30, per_body = 40;
  synth::Random random(3, 0);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 3 * per_body; ++i) {
    cloud.emplace_back(random.uniform(-30, 30), random.uniform(-30, 30), random.uniform(-30, 30));
    truth->push_back(i / per_body);
  }
  std::vector<std::vector<Eigen::Vector2d>> at(frames);
  for (int t = 0; t < frames; ++t) {
    for (int i = 0; i < 3 * per_body; ++i) {
      const int b = i / per_body;
      // Turns of a radian or more, not in step: small or proportional motions would make the
      // bodies' subspaces nearly the same.
      const Eigen::Vector3d axis = Eigen::Vector3d(1 + b, 2 - b, 0.5 + b).normalized();
      const double angle = 1.2 * std::sin(0.13 * (b + 1) * t + b);
      const Eigen::Vector3d p = Eigen::AngleAxisd(angle, axis) * cloud[i];
      at[t].emplace_back(p.x() + 100 * b + 20 * std::cos(0.2 * t + 2 * b), p.y() + 100 + 15 * std::sin(0.17 * t * b));
    }
  }
  return Trajectories::from_frames(at);
}

TEST(Ssc, SeparatesBodiesThatSpanIndependentSubspacesExactly) {
  std::vector<int> truth;
  const Trajectories tracks = three_bodies(&truth);
  const std::vector<int> labels = ssc_labels(tracks, 3, SscOptions{}, 1);
  EXPECT_TRUE(testing::same_partition(labels, truth));
  EXPECT_EQ(ssc_labels(tracks, 3, SscOptions{}, 2), labels);  // any thread count
}

TEST(Ssc, RefusesANumberOfGroupsItCannotMake) {
  std::vector<int> truth;
  const Trajectories tracks = three_bodies(&truth);
  for (int groups : {0, -1, 121}) {
    try {
      ssc_labels(tracks, groups);
      FAIL() << groups;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("groups must be in [1, 120]"), std::string::npos) << e.what();
    }
  }
}

TEST(Partition, TheTrueLinksOfAChainGiveItsJoints) {
  // Given the links as the partition, the joint stages find each hinge: within 1 px of it on
  // average over the frames at σ = 0.5 px, and the tree is the chain.
  const synth::Scene scene = synth::make_chain(synth::chain_options(3, 100, 0.5));
  const Model model = model_of_partition(scene.tracks, scene.part_of_point, ExtractOptions{});
  ASSERT_EQ(model.parts.size(), 3u);
  ASSERT_EQ(model.joints.size(), 2u);
  EXPECT_TRUE(model.parts[0].triangles.empty());
  for (const ModelJoint& j : model.joints) {
    const int hinge = std::max(j.parts[0], j.parts[1]);  // link k+1's proximal hinge joins k and k+1
    ASSERT_EQ(std::abs(j.parts[0] - j.parts[1]), 1);
    double sum = 0;
    for (int t = 0; t < model.frames; ++t) sum += (j.track[t] - scene.hinge[hinge][t]).norm();
    EXPECT_LT(sum / model.frames, 1.0) << hinge;
  }
  EXPECT_EQ(model.tree.size(), 2u);
  const std::vector<std::array<int, 2>> every = {{0, model.frames - 1}};
  for (const ModelPart& part : model.parts) EXPECT_EQ(part.seen, every);
  // A label of one point has no rigid frame: the point is unassigned, the other parts stay.
  std::vector<int> lone = scene.part_of_point;
  lone[5] = 7;
  const Model without = model_of_partition(scene.tracks, lone, ExtractOptions{});
  ASSERT_EQ(without.parts.size(), 3u);
  EXPECT_EQ(without.unassigned, std::vector<int>{scene.tracks.point_ids[5]});
  for (const ModelPart& part : without.parts) EXPECT_EQ(part.seen, every);
  std::vector<int> short_labels(scene.part_of_point.begin(), scene.part_of_point.end() - 1);
  EXPECT_THROW(model_of_partition(scene.tracks, short_labels, ExtractOptions{}), Error);
}

}  // namespace
}  // namespace armature
