// Stage 7: inaccuracy μ and the selection of joints.
#include "armature/verify.h"

#include "armature/synth/random.h"
#include "reference.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

namespace armature {
namespace {

// Parts A and B hinged at c(t); the hinge in A's frame is kA, in B's frame kB.
struct Hinged {
  Part a, b;
  Eigen::Vector2d k_a{70, -4}, k_b{-55, 9};
  std::vector<Eigen::Vector2d> joint;
};

Hinged make_hinged(int frames) {
  Hinged h;
  h.a.orientation.resize(frames);
  h.b.orientation.resize(frames);
  for (int t = 0; t < frames; ++t) {
    const double s = static_cast<double>(t) / (frames - 1);
    const Eigen::Vector2d c(300 - 80 * s, 200 + 40 * std::sin(2 * s));
    h.a.orientation[t] = 0.8 * s;
    h.b.orientation[t] = -1.1 * std::sin(4 * s);
    h.a.centroid.push_back(c - Eigen::Rotation2Dd(h.a.orientation[t]) * h.k_a);
    h.b.centroid.push_back(c - Eigen::Rotation2Dd(h.b.orientation[t]) * h.k_b);
    h.joint.push_back(c);
  }
  return h;
}

Hypothesis hypothesis(const Hinged& h, const Eigen::Vector2d& shift_in_a, int t1 = 0, int t2 = 30) {
  Hypothesis x;
  x.part_a = 0;
  x.part_b = 1;
  x.t1 = t1;
  x.t2 = t2;
  x.c_part_a = h.k_a + shift_in_a;
  x.c_part_b = h.k_b;
  x.c_world_t1 = h.a.to_world(t1, x.c_part_a);
  return x;
}

TEST(Verify, TrueJointHasZeroInaccuracyAndAShiftedOneItsShift) {
  const Hinged h = make_hinged(60);
  EXPECT_LT(inaccuracy(h.a, h.b, hypothesis(h, {0, 0})), 1e-12);
  // Moving the joint by δ in A's frame moves A's estimate by |δ| in every frame.
  EXPECT_NEAR(inaccuracy(h.a, h.b, hypothesis(h, {3, 4})), 5.0, 1e-9);
}

TEST(Verify, GivesUpOnceTheBoundIsReached) {
  const Hinged h = make_hinged(60);
  EXPECT_GE(inaccuracy(h.a, h.b, hypothesis(h, {30, 40}), 2.0), 2.0);
}

TEST(Verify, KeepsTheValidHypothesisOfLeastInaccuracyPerPair) {
  const Hinged h = make_hinged(60);
  const std::vector<Part> parts = {h.a, h.b};
  const std::vector<Hypothesis> hyps = {hypothesis(h, {3, 0}, 0, 10), hypothesis(h, {0, 1}, 5, 20),
                                        hypothesis(h, {0, 2}, 5, 30), hypothesis(h, {0, -1}, 9, 40)};
  VerifyOptions options;
  const std::vector<Joint> joints = reference::verify_hypotheses(parts, hyps, options);
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_NEAR(joints[0].inaccuracy, 1.0, 1e-9);
  // Of two equal μ the earlier hypothesis is kept.
  EXPECT_EQ(joints[0].t1, 5);
  EXPECT_EQ(joints[0].t2, 20);
  EXPECT_LT((joints[0].c_part_a - (h.k_a + Eigen::Vector2d(0, 1))).norm(), 1e-12);
  // The track is the mean of the two part-frame estimates: 0.5 px off the hinge.
  ASSERT_EQ(joints[0].track.size(), 60u);
  for (int t = 0; t < 60; ++t) EXPECT_NEAR((joints[0].track[t] - h.joint[t]).norm(), 0.5, 1e-9);
}

TEST(Verify, NoJointWhenNoHypothesisBeatsEpsV) {
  const Hinged h = make_hinged(60);
  VerifyOptions options;
  options.max_inaccuracy = 0.9;
  EXPECT_TRUE(reference::verify_hypotheses({h.a, h.b}, {hypothesis(h, {0, 1})}, options).empty());
  options.max_inaccuracy = 1.1;
  EXPECT_EQ(reference::verify_hypotheses({h.a, h.b}, {hypothesis(h, {0, 1})}, options).size(), 1u);
}

// Without refinement (the paper), the fused stage finds exactly the joints of
// generate_hypotheses + verify_hypotheses.
TEST(Verify, FindJointsEqualsGenerateThenVerify) {
  const Hinged h = make_hinged(80);
  Part c = h.b;  // a third part, joined to nothing
  for (int t = 0; t < 80; ++t) c.orientation[t] = -2 * h.b.orientation[t];
  Part d = h.a;  // and a fourth, A with its centroid 4 px off in y (a joint about 4 px off)
  for (auto& p : d.centroid) p.y() += 4;
  const std::vector<Part> parts = {h.a, h.b, c, d};
  for (double eps_v : {20.0, 3.0}) {
    VerifyOptions v;
    v.max_inaccuracy = eps_v;
    v.refine = false;
    const HypothesesOptions hyp;
    for (int threads : {1, 2}) {
      const auto fused = find_joints(parts, 80, hyp, v, threads);
      const auto plain = reference::verify_hypotheses(parts, reference::generate_hypotheses(parts, 80, hyp), v);
      ASSERT_EQ(fused.size(), plain.size());
      ASSERT_FALSE(fused.empty());
      for (size_t k = 0; k < fused.size(); ++k) {
        EXPECT_EQ(fused[k].part_a, plain[k].part_a);
        EXPECT_EQ(fused[k].part_b, plain[k].part_b);
        EXPECT_EQ(fused[k].inaccuracy, plain[k].inaccuracy);
        EXPECT_EQ(fused[k].t1, plain[k].t1);
        EXPECT_EQ(fused[k].t2, plain[k].t2);
        EXPECT_EQ(fused[k].c_part_a, plain[k].c_part_a);
        EXPECT_TRUE(fused[k].track.empty());  // computed for the joints reported only
        std::vector<Eigen::Vector2d> track;
        joint_track(parts[fused[k].part_a], parts[fused[k].part_b], fused[k].c_part_a, fused[k].c_part_b, &track);
        EXPECT_EQ(track, plain[k].track);
      }
    }
  }
}

// Least squares over every frame recovers an exact hinge from any start, and Huber's loss keeps
// frames where a part's frame slips from dragging it.
TEST(Verify, RefinementRecoversTheHingeDespiteSlippingFrames) {
  Hinged h = make_hinged(120);
  const auto [a0, b0] = refine_joint(h.a, h.b, {0, 0}, {0, 0}, 0);
  EXPECT_LT((a0 - h.k_a).norm(), 1e-9);
  EXPECT_LT((b0 - h.k_b).norm(), 1e-9);
  // Small noise on every frame, and 10 frames where A's frame is 25 px off.
  synth::Random random(4, 1);
  for (int t = 0; t < 120; ++t) h.a.centroid[t] += 0.2 * Eigen::Vector2d(random.normal(), random.normal());
  for (int t = 40; t < 50; ++t) h.a.centroid[t].x() += 25;
  const auto error = [&h](const Eigen::Vector2d& c_a) {
    double e = 0;
    for (int t = 0; t < 120; ++t) e += (h.a.to_world(t, c_a) - h.joint[t]).norm() / 120;
    return e;
  };
  const auto [plain, plain_b] = refine_joint(h.a, h.b, h.k_a, h.k_b, 0);
  const auto [robust, robust_b] = refine_joint(h.a, h.b, plain, plain_b, 5);
  EXPECT_GT(error(plain), 1.0);    // least squares is dragged by the slipping frames
  EXPECT_LT(error(robust), 0.5 * error(plain));
}

// find_joints refines the selected joint (the default): on noisy parts it is nearer the truth
// than the hypothesis it came from, and still valid.
TEST(Verify, FindJointsRefinesTheSelectedJoint) {
  Hinged h = make_hinged(100);
  synth::Random random(9, 1);
  for (int t = 0; t < 100; ++t) {
    h.a.centroid[t] += Eigen::Vector2d(random.normal(), random.normal());
    h.a.orientation[t] += 0.01 * random.normal();
  }
  VerifyOptions refined, paper;
  paper.refine = false;
  const Joint r = find_joints({h.a, h.b}, 100, {}, refined).at(0);
  const Joint p = find_joints({h.a, h.b}, 100, {}, paper).at(0);
  const auto error = [&h](const Joint& j) {
    std::vector<Eigen::Vector2d> track;
    joint_track(h.a, h.b, j.c_part_a, j.c_part_b, &track);
    double e = 0;
    for (int t = 0; t < 100; ++t) e += (track[t] - h.joint[t]).norm() / 100;
    return e;
  };
  EXPECT_LT(error(r), error(p));
  EXPECT_LT(r.inaccuracy, refined.max_inaccuracy);
  EXPECT_EQ(r.t1, p.t1);  // the same hypothesis, refined
}

TEST(Verify, ValidateNamesTheField) {
  VerifyOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.max_inaccuracy = -3;
  EXPECT_NE(o.validate().find("eps_v: must be in (0, inf), got -3"), std::string::npos);
}

}  // namespace
}  // namespace armature
