// The sequential RANSAC peer.
#include "armature/ransac.h"

#include "partition.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace armature {
namespace {

// Three planar rigid bodies, each turning and drifting its own way, apart; exact positions but
// for a small noise that gives the scale s something to measure.
Trajectories three_bodies(std::vector<int>* truth) {
  const int frames = 40, per_body = 30;
  std::vector<Eigen::Vector2d> shape;
  for (int i = 0; i < 3 * per_body; ++i) {
    shape.emplace_back(std::fmod(37.0 * i, 50.0) - 25, std::fmod(53.0 * i, 40.0) - 20);
    truth->push_back(i / per_body);
  }
  std::vector<std::vector<Eigen::Vector2d>> at(frames);
  for (int t = 0; t < frames; ++t) {
    for (int i = 0; i < 3 * per_body; ++i) {
      const int b = i / per_body;
      const Eigen::Vector2d wobble(0.05 * std::sin(1.7 * i + 0.9 * t), 0.05 * std::cos(2.3 * i + 1.1 * t));
      at[t].push_back(Eigen::Rotation2Dd(0.5 * std::sin(0.1 * (b + 1) * t + b)) * shape[i] +
                      Eigen::Vector2d(120 * b + 3 * t * (b - 1), 100 + 2 * t * b) + wobble);
    }
  }
  return Trajectories::from_frames(at);
}

TEST(Ransac, FindsIndependentRigidBodiesToldOrNot) {
  std::vector<int> truth;
  const Trajectories tracks = three_bodies(&truth);
  EXPECT_TRUE(testing::same_partition(ransac_labels(tracks, 3), truth));
  const std::vector<int> untold = ransac_labels(tracks, 0);
  EXPECT_TRUE(testing::same_partition(untold, truth));
  EXPECT_EQ(ransac_labels(tracks, 0), untold);  // seeded
}

TEST(Ransac, RefusesANumberOfGroupsItCannotMake) {
  std::vector<int> truth;
  const Trajectories tracks = three_bodies(&truth);
  for (int groups : {-1, 91}) {
    try {
      ransac_labels(tracks, groups);
      FAIL() << groups;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("groups must be in [0, 90]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace armature
