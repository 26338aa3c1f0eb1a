// Stage 6: window boundaries and Eq. 2.
#include "armature/hypotheses.h"

#include "reference.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

namespace armature {
namespace {

TEST(Hypotheses, WindowBoundaries) {
  std::vector<int> expected;
  for (int t = 0; t <= 100; t += 5) expected.push_back(t);
  EXPECT_EQ(window_boundaries(101, 20), expected);
  EXPECT_EQ(window_boundaries(5, 20), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(window_boundaries(2, 20), (std::vector<int>{0, 1}));
  EXPECT_EQ(window_boundaries(300, 1), (std::vector<int>{0, 299}));
}

// Two parts hinged at c(t), each turning by its own angle, centroids at fixed offsets.
struct Hinged {
  Part a, b;
  std::vector<Eigen::Vector2d> joint;
};

Hinged make_hinged(int frames, double turn_a, double turn_b) {
  Hinged h;
  for (Part* p : {&h.a, &h.b}) p->orientation.resize(frames);
  for (int t = 0; t < frames; ++t) {
    const double s = static_cast<double>(t) / (frames - 1);
    const Eigen::Vector2d c(200 + 50 * s, 100 - 30 * s * s);
    h.a.orientation[t] = turn_a * s;
    h.b.orientation[t] = turn_b * std::sin(2 * s);
    h.a.centroid.push_back(c + Eigen::Rotation2Dd(h.a.orientation[t]) * Eigen::Vector2d(-70, 4));
    h.b.centroid.push_back(c + Eigen::Rotation2Dd(h.b.orientation[t]) * Eigen::Vector2d(55, -9));
    h.joint.push_back(c);
  }
  return h;
}

TEST(Hypotheses, SolvesEq2ExactlyForAHinge) {
  const Hinged h = make_hinged(50, -0.6, 1.5);
  for (int t1 : {0, 10, 20}) {
    for (int t2 : {30, 49}) {
      const auto c = solve_joint(h.a, h.b, t1, t2, 0.4);
      ASSERT_TRUE(c.has_value()) << t1 << "," << t2;
      EXPECT_LT((*c - h.joint[t1]).norm(), 1e-9);
    }
  }
}

TEST(Hypotheses, NoHypothesisWithoutEnoughRelativeRotation) {
  const Hinged h = make_hinged(50, -0.6, 1.5);
  // Between frames 0 and 3 the parts turn by −0.04 and 0.18 rad: 0.22 < ε_a.
  EXPECT_FALSE(solve_joint(h.a, h.b, 0, 3, 0.4).has_value());
  EXPECT_TRUE(solve_joint(h.a, h.b, 0, 3, 0.2).has_value());
  // A relative turn of 2π ± 0.1 is as singular as no turn.
  Hinged spin = make_hinged(50, 2 * M_PI + 0.1, 0);
  EXPECT_FALSE(solve_joint(spin.a, spin.b, 0, 49, 0.4).has_value());
}

TEST(Hypotheses, EveryPairOfPartsAndInstantsInOrder) {
  const Hinged h = make_hinged(101, -0.6, 1.5);
  Part c = h.b;  // a third part: B's copy turning the other way
  for (int t = 0; t < 101; ++t) c.orientation[t] = -h.b.orientation[t];
  const std::vector<Part> parts = {h.a, h.b, c};
  HypothesesOptions options;
  const auto hyps = reference::generate_hypotheses(parts, 101, options);
  ASSERT_FALSE(hyps.empty());
  size_t expected = 0;
  const auto instants = window_boundaries(101, 20);
  for (int pa = 0; pa < 3; ++pa) {
    for (int pb = pa + 1; pb < 3; ++pb) {
      for (size_t i = 0; i < instants.size(); ++i) {
        for (size_t j = i + 1; j < instants.size(); ++j) {
          expected += solve_joint(parts[pa], parts[pb], instants[i], instants[j], 0.4).has_value();
        }
      }
    }
  }
  EXPECT_EQ(hyps.size(), expected);
  for (size_t k = 0; k < hyps.size(); ++k) {
    const Hypothesis& x = hyps[k];
    EXPECT_LT(x.part_a, x.part_b);
    EXPECT_LT(x.t1, x.t2);
    if (k > 0) {
      const Hypothesis& w = hyps[k - 1];
      EXPECT_LT(std::tie(w.part_a, w.part_b, w.t1, w.t2), std::tie(x.part_a, x.part_b, x.t1, x.t2));
    }
    // The stored part-frame coordinates map back to c at t1.
    EXPECT_LT((parts[x.part_a].to_world(x.t1, x.c_part_a) - x.c_world_t1).norm(), 1e-9);
    EXPECT_LT((parts[x.part_b].to_world(x.t1, x.c_part_b) - x.c_world_t1).norm(), 1e-9);
  }
  // Between the true hinge pair, every hypothesis is the hinge.
  for (const Hypothesis& x : hyps) {
    if (x.part_a == 0 && x.part_b == 1) {
      EXPECT_LT((x.c_world_t1 - h.joint[x.t1]).norm(), 1e-9);
    }
  }
}

TEST(Hypotheses, ValidateNamesTheField) {
  HypothesesOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.min_rotation = 3.5;
  EXPECT_NE(o.validate().find("eps_a"), std::string::npos);
  o = {};
  o.num_windows = 0;
  EXPECT_NE(o.validate().find("windows"), std::string::npos);
}

}  // namespace
}  // namespace armature
