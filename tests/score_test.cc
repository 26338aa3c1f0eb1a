// Scoring on hand-made cases with known answers.
#include "armature/eval/gate.h"
#include "armature/eval/score.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace armature::eval {
namespace {

// Truth: 3 links (parts 0–1–2) of 4 points each, joints 0–1 and 1–2 at fixed positions.
synth::Truth truth3(int frames = 5) {
  synth::Truth t;
  t.frames = frames;
  for (int p = 0; p < 3; ++p) {
    t.parts.push_back({p, 0, p - 1, "l" + std::to_string(p), 100.0, 20.0, false, {}});
    for (int k = 0; k < 4; ++k) t.points.push_back({4 * p + k, synth::PointKind::kLink, p, 0});
  }
  for (int j = 0; j < 2; ++j) {
    t.joints.push_back({{j, j + 1}, std::vector<Eigen::Vector2d>(frames, Eigen::Vector2d(100.0 * (j + 1), 50)), 0});
  }
  return t;
}

Model model_with(const std::vector<std::vector<int>>& parts, int frames = 5) {
  Model m;
  m.frames = frames;
  m.num_points = 12;
  for (size_t p = 0; p < parts.size(); ++p) m.parts.push_back({static_cast<int>(p), 0, parts[p], {}, {}});
  return m;
}

ModelJoint joint(int a, int b, Eigen::Vector2d at, int frames = 5) {
  ModelJoint j;
  j.parts = {a, b};
  j.local_a = j.local_b = Eigen::Vector2d::Zero();
  j.track.assign(frames, at);
  return j;
}

TEST(Score, PermutedLabellingScoresZeroError) {
  // Found parts in another order than the true ones.
  Model m = model_with({{8, 9, 10, 11}, {0, 1, 2, 3}, {4, 5, 6, 7}});
  m.joints = {joint(1, 2, {100, 50}), joint(0, 2, {200, 50})};
  m.tree = {{2, 1}, {2, 0}};
  const Metrics s = score(truth3(), m);
  EXPECT_EQ(s.grouping.misclassification, 0.0);
  EXPECT_EQ(s.grouping.unassigned, 0.0);
  EXPECT_EQ(s.grouping.split + s.grouping.mixed, 0.0);
  EXPECT_DOUBLE_EQ(s.grouping.ari, 1.0);
  EXPECT_EQ(s.grouping.over_segmented, 0);
  EXPECT_EQ(s.grouping.under_segmented, 0);
  EXPECT_EQ(s.joints.matched, 2);
  EXPECT_EQ(s.joints.recall, 1.0);
  EXPECT_EQ(s.joints.precision, 1.0);
  EXPECT_EQ(s.joints.error_mean, 0.0);
  EXPECT_EQ(s.tree.precision, 1.0);
  EXPECT_EQ(s.tree.recall, 1.0);
}

TEST(Score, UnassignedAndMergedPointsAreMisclassified) {
  // True parts 0 and 1 merged, points 10 and 11 unassigned. The best matching gives the merged
  // part to one true part (4 right) and {8, 9} to part 2 (2 right): 6 of 12 wrong.
  const Model m = model_with({{0, 1, 2, 3, 4, 5, 6, 7}, {8, 9}});
  const Metrics s = score(truth3(), m);
  EXPECT_NEAR(s.grouping.misclassification, 6.0 / 12, 1e-12);
  EXPECT_NEAR(s.grouping.unassigned, 2.0 / 12, 1e-12);
  // The other four wrong are the merged part's points of the true part it is not matched to.
  EXPECT_NEAR(s.grouping.mixed, 4.0 / 12, 1e-12);
  EXPECT_EQ(s.grouping.split, 0.0);
  EXPECT_EQ(s.grouping.under_segmented, 1);
  EXPECT_EQ(s.grouping.parts_found, 2);
  EXPECT_EQ(s.grouping.parts_true, 3);
  EXPECT_LT(s.grouping.ari, 1.0);
  EXPECT_TRUE(std::isnan(s.joints.error_mean));
  EXPECT_EQ(s.joints.recall, 0.0);
  EXPECT_TRUE(std::isnan(s.joints.precision));
}

TEST(Score, OverSegmentationAndARIByHand) {
  // True part 0 split in two halves.
  const Model m = model_with({{0, 1}, {2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11}});
  const Metrics s = score(truth3(), m);
  EXPECT_NEAR(s.grouping.misclassification, 2.0 / 12, 1e-12);
  EXPECT_EQ(s.grouping.over_segmented, 1);
  // ARI by hand: pairs together in both = 1 + 1 + 6 + 6 = 14; truth pairs a = 3·6 = 18;
  // found pairs b = 1 + 1 + 6 + 6 = 14; n pairs = 66; expected = 18·14/66.
  const double expected = 18.0 * 14 / 66;
  EXPECT_NEAR(s.grouping.ari, (14 - expected) / (0.5 * (18 + 14) - expected), 1e-12);
}

TEST(Score, JointErrorsRecallPrecisionAndRelativeError) {
  Model m = model_with({{0, 1, 2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11}});
  m.joints = {joint(0, 1, {103, 54}),   // 5 px off
              joint(1, 2, {200, 52}),   // 2 px off
              joint(0, 2, {150, 50})};  // no such true joint
  m.tree = {{0, 1}, {0, 2}};
  const Metrics s = score(truth3(), m);
  EXPECT_EQ(s.joints.matched, 2);
  EXPECT_NEAR(s.joints.precision, 2.0 / 3, 1e-12);
  EXPECT_NEAR(s.joints.error_mean, 3.5, 1e-12);
  EXPECT_NEAR(s.joints.error_median, 3.5, 1e-12);
  EXPECT_NEAR(s.joints.error_max, 5.0, 1e-12);
  EXPECT_NEAR(s.joints.relative_error_mean, 0.035, 1e-12);
  EXPECT_NEAR(s.tree.precision, 0.5, 1e-12);
  EXPECT_NEAR(s.tree.recall, 0.5, 1e-12);
  // Per true joint: the found joint matched to it and its error, in the report too.
  ASSERT_EQ(s.joints.matches.size(), 2u);
  EXPECT_EQ(s.joints.matches[0].true_parts, (std::array<int, 2>{0, 1}));
  EXPECT_EQ(s.joints.matches[0].found, 0);
  EXPECT_NEAR(s.joints.matches[0].error, 5.0, 1e-12);
  EXPECT_EQ(s.joints.matches[1].found_parts, (std::array<int, 2>{1, 2}));
  EXPECT_NEAR(s.joints.matches[1].error, 2.0, 1e-12);
  const std::string text = brief_report(s);
  EXPECT_NE(text.find("true joint 0-1: matched by joint 0-1, error 5 px"), std::string::npos) << text;
  EXPECT_NE(text.find("true joint 1-2: matched by joint 1-2, error 2 px"), std::string::npos) << text;
  m.joints.resize(1);
  const Metrics one = score(truth3(), m);
  EXPECT_EQ(one.joints.matches[1].found, -1);
  EXPECT_NE(brief_report(one).find("true joint 1-2: not matched"), std::string::npos) << brief_report(one);
  EXPECT_TRUE(metrics_to_json(one)["joints"]["matches"][1]["found"].is_null());
}

TEST(Score, ThreePartsOnOnePivotAreFoundByAnyTwoOfTheirJoints) {
  // Parts 0 and 2 both hinged to part 1 at one point: 0–2 is as true a joint as 0–1 or 1–2.
  synth::Truth t = truth3();
  t.joints[1].track = t.joints[0].track;  // (100, 50)
  Model m = model_with({{0, 1, 2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11}});
  m.joints = {joint(0, 1, {103, 54}),   // 5 px off
              joint(0, 2, {100, 52}),   // 2 px off
              joint(1, 2, {100, 51})};  // a third joint on a pivot of two adds nothing
  m.tree = {{0, 1}, {0, 2}};
  Metrics s = score(t, m);
  EXPECT_EQ(s.joints.matched, 2);
  EXPECT_NEAR(s.joints.precision, 2.0 / 3, 1e-12);
  EXPECT_NEAR(s.joints.error_mean, 1.5, 1e-12);  // the nearest two: 1 and 2 px
  EXPECT_EQ(s.tree.recall, 1.0);
  EXPECT_EQ(s.tree.precision, 1.0);

  // 0.1 px apart is two pivots: 0–2 is not a joint.
  t.joints[1].track.assign(5, Eigen::Vector2d(100.1, 50));
  s = score(t, m);
  EXPECT_EQ(s.joints.matched, 2);                // 0–1 and 1–2
  EXPECT_NEAR(s.joints.error_mean, 3.0, 0.1);    // 5 and about 1 px
  EXPECT_NEAR(s.tree.recall, 0.5, 1e-12);        // the tree's 0–2 is not true
}

TEST(Score, UnlabelledPointsAreRightWhenUnassignedAndBackgroundCanBeLeftOut) {
  synth::Truth t = truth3();
  t.parts.push_back({3, 1, -1, "background", 0, 0, true, {}});
  t.points.push_back({12, synth::PointKind::kBackground, 3, 1});
  t.points.push_back({13, synth::PointKind::kOutlier, -1, -1});
  Model m = model_with({{0, 1, 2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11, 12}});
  m.num_points = 14;
  Metrics s = score(t, m);
  EXPECT_EQ(s.grouping.points, 14);
  EXPECT_NEAR(s.grouping.misclassification, 1.0 / 14, 1e-12);  // the background point
  ScoreOptions no_background;
  no_background.background = false;
  s = score(t, m, no_background);
  EXPECT_EQ(s.grouping.points, 13);
  EXPECT_EQ(s.grouping.misclassification, 0.0);
  EXPECT_EQ(s.grouping.parts_true, 3);
  ScoreOptions no_unlabelled;
  no_unlabelled.unlabelled = false;
  EXPECT_EQ(score(t, m, no_unlabelled).grouping.points, 13);
}

TEST(Score, MismatchedFilesAreRefused) {
  EXPECT_THROW(score(truth3(5), model_with({{0}}, 6)), Error);
  Model m = model_with({{0}});
  m.num_points = 11;
  EXPECT_THROW(score(truth3(), m), Error);
}

TEST(Score, JsonHasEveryMetric) {
  const auto j = metrics_to_json(score(truth3(), model_with({{0, 1, 2, 3}})));
  for (const char* g : {"grouping", "joints", "tree"}) EXPECT_TRUE(j.contains(g)) << g;
  EXPECT_TRUE(j["joints"]["error_mean"].is_null());
  EXPECT_EQ(j["grouping"]["parts_true"], 3);
}

}  // namespace
}  // namespace armature::eval

namespace armature::eval {
namespace {

// Every metric of the table is in the text report, with its label, in its unit.
TEST(Score, TextReportShowsEveryMetricInItsUnit) {
  Metrics m;
  m.grouping.misclassification = 0.25;
  m.joints.error_mean = 1.5;
  m.joints.error_median = std::numeric_limits<double>::quiet_NaN();
  m.joints.true_joints = 3;
  const std::string text = brief_report(m);
  for (const MetricSpec& s : metric_table()) EXPECT_NE(text.find(s.label + " "), std::string::npos) << s.name;
  EXPECT_NE(text.find("misclassification 25.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("joint error 1.5 px"), std::string::npos) << text;
  EXPECT_NE(text.find("joint error (median) –"), std::string::npos) << text;
  EXPECT_NE(text.find("true joints 3,"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

// Each metric has one direction; the gate reads it from the table.
TEST(Score, MetricDirectionsComeFromTheTable) {
  EXPECT_TRUE(lower_is_better("joints.error_mean"));
  EXPECT_FALSE(lower_is_better("joints.recall"));
  EXPECT_FALSE(lower_is_better("joints.found"));  // a count: neither
  for (const MetricSpec& s : metric_table()) {
    EXPECT_EQ(lower_is_better(s.name), s.better == Better::kLower) << s.name;
    EXPECT_EQ(find_metric(s.name), &s);
  }
  EXPECT_EQ(find_metric("joints.colour"), nullptr);
}

}  // namespace
}  // namespace armature::eval

namespace armature::eval {
namespace {

TEST(CompareLabels, TheMisclassifiedPointsAreUnassignedSplitOffOrMixedIn) {
  // Class 0: three points in part 5, one unassigned. Class 1: one point in part 5 (paired with
  // class 0), three in part 7 (paired with it), two in part 9 (paired with none). A point of
  // no class in part 7 is mixed in; one left unassigned is right.
  const std::vector<int> truth = {0, 0, 0, 0, 1, 1, 1, 1, 1, 1, -1, -1};
  const std::vector<int> found = {5, 5, 5, -1, 5, 7, 7, 7, 9, 9, 7, -1};
  const LabelAgreement a = compare_labels(truth, found);
  EXPECT_DOUBLE_EQ(a.misclassification, 5.0 / 12);
  EXPECT_DOUBLE_EQ(a.unassigned, 2.0 / 12);
  EXPECT_DOUBLE_EQ(a.split, 2.0 / 12);
  EXPECT_DOUBLE_EQ(a.mixed, 2.0 / 12);
  EXPECT_DOUBLE_EQ(a.misclassification, a.unassigned - 1.0 / 12 + a.split + a.mixed);
  // Swapping the roles (more classes than parts) pairs the same way round.
  const LabelAgreement b = compare_labels({0, 0, 1, 1, 2}, {4, 4, 4, 4, 4});
  EXPECT_DOUBLE_EQ(b.misclassification, 3.0 / 5);
  EXPECT_DOUBLE_EQ(b.split, 0.0);
  EXPECT_DOUBLE_EQ(b.mixed, 3.0 / 5);
}

TEST(CompareLabels, ManyFoundPartsCostTheirPointsNotTheirSquare) {
  // 20 000 points of two true parts, each point a part of its own: the matching keeps two of
  // them (once a dense 20 000² assignment, 3.3 GB and over a minute).
  const int n = 20000;
  std::vector<int> truth(n), found(n);
  for (int i = 0; i < n; ++i) {
    truth[i] = i % 2;
    found[i] = i;
  }
  const LabelAgreement a = compare_labels(truth, found);
  EXPECT_DOUBLE_EQ(a.misclassification, 1.0 - 2.0 / n);
  // The matching is the best one-to-one: true part 0 in three pieces (60, 30, 10 points), true
  // part 1 mostly in the first piece (50) and a piece of its own (40): 0 ↔ its 30-piece would
  // lose; the best is 60 + 40.
  std::vector<int> t, f;
  auto add = [&](int count, int tl, int fl) {
    for (int k = 0; k < count; ++k) {
      t.push_back(tl);
      f.push_back(fl);
    }
  };
  add(60, 0, 0);
  add(30, 0, 1);
  add(10, 0, 2);
  add(50, 1, 0);
  add(40, 1, 3);
  const LabelAgreement pieces = compare_labels(t, f);
  EXPECT_DOUBLE_EQ(pieces.misclassification, 1.0 - 100.0 / 190);
  // Its misclassified points: part 0's 30- and 10-pieces, paired with no class, and part 1's
  // 50 points in the piece paired with part 0.
  EXPECT_DOUBLE_EQ(pieces.split, 40.0 / 190);
  EXPECT_DOUBLE_EQ(pieces.mixed, 50.0 / 190);
  EXPECT_DOUBLE_EQ(pieces.unassigned, 0.0);
  // Many labels on both sides are refused, by name.
  std::vector<int> many(2 * kMaxMatchedGroups + 2);
  for (size_t i = 0; i < many.size(); ++i) many[i] = static_cast<int>(i / 2);
  try {
    compare_labels(many, many);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("matching is limited to 200"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armature::eval
