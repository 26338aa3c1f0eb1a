// The oracle: the true partition, least-squares part frames and joints.
#include "armature/eval/oracle.h"

#include "armature/eval/score.h"
#include "armature/eval/sweep.h"
#include "armature/model_json.h"
#include "armature/synth/analytic.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armature::eval {
namespace {

// The truth of an analytic chain: its links, hinges and exact joint tracks.
synth::Truth truth_of(const synth::Scene& scene) {
  synth::Truth t;
  t.frames = scene.tracks.num_frames;
  for (size_t j = 0; j < scene.angle.size(); ++j) {
    synth::TruthPart p;
    p.id = static_cast<int>(j);
    p.parent = static_cast<int>(j) - 1;
    p.length = 160;
    t.parts.push_back(p);
  }
  for (int i = 0; i < scene.tracks.num_points(); ++i) {
    t.points.push_back({scene.tracks.point_ids[i], synth::PointKind::kLink, scene.part_of_point[i], 0});
  }
  for (size_t j = 0; j < scene.joint_tracks.size(); ++j) {
    t.joints.push_back({{static_cast<int>(j), static_cast<int>(j) + 1}, scene.joint_tracks[j], 0});
  }
  return t;
}

TEST(Oracle, FindsExactJointsOnANoiselessChain) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(4));
  const synth::Truth truth = truth_of(scene);
  const Model model = oracle_model(scene.tracks, truth);
  ASSERT_EQ(model.parts.size(), 4u);
  ASSERT_EQ(model.joints.size(), 3u);
  EXPECT_EQ(model.tree.size(), 3u);
  const Metrics m = score(truth, model);
  EXPECT_EQ(m.grouping.misclassification, 0.0);
  EXPECT_EQ(m.joints.recall, 1.0);
  EXPECT_EQ(m.joints.precision, 1.0);
  EXPECT_LT(m.joints.error_max, 1e-6);
  for (const ModelJoint& j : model.joints) EXPECT_LT(j.inaccuracy, 1e-6);
}

TEST(Oracle, SaysOverWhichFramesEachPartAndJointWasSeen) {
  // The last link's tracks unseen over frames 30..49 but two, and all of them over 60..69: the
  // link is seen wherever two of its points are. It has no track seen in every frame: its frames
  // come from its tracks complete over 0..29 and reach the others (frame_part), so it has a pose
  // wherever it is seen, and its joint is exact there and null in 60..69.
  const synth::Scene scene = synth::make_chain(synth::chain_options(3));
  Trajectories tracks = scene.tracks;
  const int frames = tracks.num_frames;
  tracks.seen.assign(tracks.p_image.size(), 1);
  int kept = 0;
  for (int i = 0; i < tracks.num_points(); ++i) {
    if (scene.part_of_point[i] != 2) continue;
    const bool keep_30_to_49 = kept++ < 2;
    for (int t = 0; t < frames; ++t) {
      if ((t >= 30 && t < 50 && !keep_30_to_49) || (t >= 60 && t < 70)) {
        tracks.seen[static_cast<size_t>(i) * frames + t] = 0;
        tracks.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
      }
    }
  }
  const Model model = oracle_model(tracks, truth_of(scene));
  ASSERT_EQ(model.parts.size(), 3u);
  ASSERT_EQ(model.joints.size(), 2u);
  const std::vector<std::array<int, 2>> all = {{0, frames - 1}}, gap = {{0, 59}, {70, frames - 1}};
  EXPECT_EQ(model.parts[0].seen, all);
  EXPECT_EQ(model.parts[1].seen, all);
  EXPECT_EQ(model.parts[2].seen, gap);
  EXPECT_EQ(model.joints[0].seen, all);
  EXPECT_EQ(model.joints[1].seen, gap);
  for (int t = 0; t < frames; ++t) {
    if (t >= 60 && t < 70) {
      EXPECT_FALSE(model.joints[1].track[t].allFinite()) << "frame " << t;
    } else {
      EXPECT_LT((model.joints[1].track[t] - scene.joint_tracks[1][t]).norm(), 1e-6) << "frame " << t;
    }
  }
  // Written and read back; a model that says otherwise is refused naming the field.
  const Model back = parse_model_json(model_to_json(model).dump(), "m");
  EXPECT_EQ(back.parts[2].seen, gap);
  EXPECT_EQ(back.joints[0].seen, all);
  EXPECT_EQ(back.joints[1].seen, gap);
  nlohmann::ordered_json bad = model_to_json(model);
  bad["parts"][2]["seen"] = {{0, 59}, {50, 80}};
  try {
    parse_model_json(bad.dump(), "m");
    ADD_FAILURE() << "overlapping intervals were read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m: parts[2].seen[1]: expected ascending, disjoint"), std::string::npos)
        << e.what();
  }
}

TEST(Oracle, NoiseMovesItsJointsByLittle) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(3, 200, 1.0));
  const synth::Truth truth = truth_of(scene);
  const Metrics m = score(truth, oracle_model(scene.tracks, truth));
  EXPECT_EQ(m.joints.recall, 1.0);
  // Some 40 points a link at σ = 1 px: the least-squares joint is well inside a pixel.
  EXPECT_LT(m.joints.error_mean, 0.5);
  EXPECT_GT(m.joints.error_mean, 0.0);
}

TEST(Oracle, RefusesATruthOfOtherTracks) {
  const synth::Scene a = synth::make_chain(synth::chain_options(2, 50));
  const synth::Scene b = synth::make_chain(synth::chain_options(2, 60));
  EXPECT_THROW(oracle_model(a.tracks, truth_of(b)), Error);
}

nlohmann::ordered_json config(const char* methods) {
  return nlohmann::ordered_json::parse(std::string(R"({"name": "o", "frames": 80, "seeds": [1],
    "scenes": [{"scene": "chain"}], "grids": [{"sigma": [0.5]}], "methods": )") + methods + "}");
}

TEST(Oracle, SweepsReportEveryMethodsErrorAgainstIt) {
  const SweepConfig c = parse_sweep_config(config(R"({"default": {}, "oracle": {"method": "oracle"}})"), "c");
  ASSERT_EQ(c.methods[1].kind, MethodKind::kOracle);
  const std::vector<RunResult> r = execute_run(c, plan_runs(c)[0]);
  ASSERT_EQ(r.size(), 2u);
  ASSERT_TRUE(r[0].error.empty() && r[1].error.empty());
  EXPECT_DOUBLE_EQ(r[0].metrics.joints.error_vs_oracle, r[0].metrics.joints.error_mean / r[1].metrics.joints.error_mean);
  EXPECT_EQ(r[1].metrics.joints.error_vs_oracle, 1.0);
  // Without an oracle the ratio is undefined.
  const SweepConfig alone = parse_sweep_config(config(R"({"default": {}})"), "c");
  EXPECT_TRUE(std::isnan(execute_run(alone, plan_runs(alone)[0])[0].metrics.joints.error_vs_oracle));
  EXPECT_THROW(parse_sweep_config(config(R"({"o": {"method": "oracle", "eps_r": 3}})"), "c"), Error);
  EXPECT_THROW(parse_sweep_config(config(R"({"o": {"method": "psychic"}})"), "c"), Error);
}

}  // namespace
}  // namespace armature::eval
