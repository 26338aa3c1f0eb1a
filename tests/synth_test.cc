// The Box2D generator: determinism, rigidity, observability, Box2D's joint error, and an
// end-to-end run through the extraction library.
#include "armature/synth/generate.h"

#include "armature/extract.h"
#include "armature/hypotheses.h"
#include "armature/json.h"
#include "armature/trajectories_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

namespace armature::synth {
namespace {

SynthOptions options(const std::string& scene, uint64_t seed, int frames = 150) {
  SynthOptions o;
  o.scene = scene;
  o.seed = seed;
  o.frames = frames;
  return o;
}

std::vector<std::string> scene_names() {
  std::vector<std::string> out;
  for (const SceneInfo& info : scene_catalogue()) out.push_back(info.name);
  return out;
}

TEST(Synth, SameArgumentsGiveTheSameBytesAnotherSeedOthers) {
  SynthOptions o = options("human", 7);
  o.features.sigma = 1;
  o.features.elastic = 2;
  o.features.outliers = 0.05;
  o.features.sliding = 3;
  const auto a = generate(o), b = generate(o);
  EXPECT_EQ(trajectories_to_csv(a.tracks), trajectories_to_csv(b.tracks));
  EXPECT_EQ(truth_to_json(a.truth).dump(), truth_to_json(b.truth).dump());
  o.seed = 8;
  const auto c = generate(o);
  EXPECT_NE(trajectories_to_csv(a.tracks), trajectories_to_csv(c.tracks));
  EXPECT_NE(truth_to_json(a.truth).dump(), truth_to_json(c.truth).dump());
}

TEST(Synth, WrittenFilesAreByteIdenticalOnRerun) {
  const auto dir = std::filesystem::temp_directory_path() / "armature_synth_test";
  std::filesystem::remove_all(dir);
  SynthOptions o = options("chain", 3, 60);
  o.features.sigma = 0.5;
  write_synth_output(generate(o), (dir / "a").string());
  write_synth_output(generate(o), (dir / "b").string());
  for (const char* f : {"tracks.csv", "truth.json"}) {
    EXPECT_EQ(read_text_file((dir / "a" / f).string()), read_text_file((dir / "b" / f).string())) << f;
  }
  std::filesystem::remove_all(dir);
}

// With zero noise, every pair of points of one link keeps its distance, and every point keeps
// its distance to the link's joints (up to Box2D's joint error).
TEST(Synth, NoiselessLinksAreRigid) {
  for (const std::string& scene : scene_names()) {
    SCOPED_TRACE(scene);
    const SynthOutput out = generate(options(scene, 5));
    const Trajectories& tr = out.tracks;
    const Truth& truth = out.truth;
    std::map<int, std::vector<int>> points_of_part;
    for (const TruthPoint& p : truth.points) {
      if (p.part >= 0) points_of_part[p.part].push_back(p.id);
    }
    ASSERT_FALSE(points_of_part.empty());
    double worst_pair = 0, worst_joint = 0;
    for (const auto& [part, ids] : points_of_part) {
      for (size_t a = 0; a < ids.size(); ++a) {
        for (size_t b = a + 1; b < ids.size(); ++b) {
          const double d0 = (tr.at(0, ids[a]) - tr.at(0, ids[b])).norm();
          for (int t = 1; t < tr.num_frames; ++t) {
            worst_pair = std::max(worst_pair, std::abs((tr.at(t, ids[a]) - tr.at(t, ids[b])).norm() - d0));
          }
        }
      }
      for (const TruthJoint& j : truth.joints) {
        if (j.parts[0] != part && j.parts[1] != part) continue;
        for (int id : ids) {
          const double d0 = (tr.at(0, id) - j.track[0]).norm();
          for (int t = 1; t < tr.num_frames; ++t) {
            worst_joint = std::max(worst_joint, std::abs((tr.at(t, id) - j.track[t]).norm() - d0));
          }
        }
      }
    }
    EXPECT_LT(worst_pair, 1e-3);
    EXPECT_LT(worst_joint, truth.max_constraint_error + 1e-3);
  }
}

TEST(Synth, Box2DJointErrorIsBelowFiveHundredthsOfAPixel) {
  for (const std::string& scene : scene_names()) {
    for (uint64_t seed : {1, 2, 3}) {
      const SynthOutput out = generate(options(scene, seed, 300));
      EXPECT_LT(out.truth.max_constraint_error, 0.05) << scene << " seed " << seed;
      for (const TruthJoint& j : out.truth.joints) EXPECT_LE(j.constraint_error, out.truth.max_constraint_error);
    }
  }
}

// Every joint turns relative to its parent by more than ε_a = 0.4 rad between two of the
// window boundaries the method uses, so every joint is observable.
TEST(Synth, EveryJointIsObservable) {
  for (const std::string& scene : scene_names()) {
    for (uint64_t seed : {1, 2, 3, 4}) {
      const SceneSpec spec = make_scene(scene, {}, seed);
      SimulationOptions so;
      so.frames = 200;
      so.seed = seed;
      const Simulation sim = simulate(spec, so);
      const std::vector<int> instants = window_boundaries(so.frames, 20);
      for (const JointTrack& j : sim.joints) {
        double widest = 0;
        for (int t1 : instants) {
          for (int t2 : instants) widest = std::max(widest, std::abs(j.relative_angle[t2] - j.relative_angle[t1]));
        }
        EXPECT_GT(widest, 0.4) << scene << " seed " << seed << " joint " << j.parent << "-" << j.child;
      }
    }
  }
}

TEST(Synth, ScenesHaveTheirParts) {
  EXPECT_EQ(generate(options("chain", 1, 20)).truth.parts.size(), 3u);
  SynthOptions chain8 = options("chain", 1, 20);
  chain8.params = {{"links", 8}};
  EXPECT_EQ(generate(chain8).truth.joints.size(), 7u);
  EXPECT_EQ(generate(options("finger", 1, 20)).truth.parts.size(), 3u);
  const Truth human = generate(options("human", 1, 20)).truth;
  EXPECT_EQ(human.parts.size(), 10u);
  EXPECT_EQ(human.joints.size(), 9u);
  SynthOptions no_legs = options("human", 1, 20);
  no_legs.params = {{"legs", 0}};
  EXPECT_EQ(generate(no_legs).truth.parts.size(), 6u);
  const Truth two = generate(options("two-objects", 1, 20)).truth;
  ASSERT_EQ(two.parts.size(), 6u);  // 2 + 3 links and the background
  EXPECT_TRUE(two.parts.back().background);
  std::set<int> objects;
  for (const TruthPart& p : two.parts) objects.insert(p.object);
  EXPECT_EQ(objects.size(), 3u);
  SynthOptions random = options("random", 4, 20);
  random.params = {{"links", 9}};
  const Truth tree = generate(random).truth;
  EXPECT_EQ(tree.parts.size(), 9u);
  for (const TruthPart& p : tree.parts) EXPECT_LT(p.parent, p.id);
}

TEST(Synth, ExtraTracksAreLabelled) {
  SynthOptions o = options("chain", 2, 30);
  o.features.outliers = 0.1;
  o.features.sliding = 4;
  const Truth t = generate(o).truth;
  int outliers = 0, sliding = 0, links = 0;
  for (const TruthPoint& p : t.points) {
    outliers += p.kind == PointKind::kOutlier;
    sliding += p.kind == PointKind::kSliding;
    links += p.kind == PointKind::kLink;
    if (p.kind != PointKind::kLink) {
      EXPECT_EQ(p.part, -1);
    }
  }
  EXPECT_EQ(sliding, 4);
  EXPECT_EQ(outliers, static_cast<int>(std::lround(0.1 * (links + sliding))));
}

TEST(Synth, DropoutHidesOneIntervalOfEachCutTrackAndNothingElse) {
  SynthOptions o = options("human", 3, 100);
  o.features.sigma = 0.5;
  const SynthOutput whole = generate(o);
  o.features.dropout = 0.3;
  const SynthOutput cut = generate(o);
  ASSERT_FALSE(cut.tracks.complete());
  ASSERT_EQ(cut.tracks.num_points(), whole.tracks.num_points());
  int gapped = 0;
  for (int i = 0; i < cut.tracks.num_points(); ++i) {
    int runs = 0, hidden = 0;
    for (int t = 0; t < cut.tracks.num_frames; ++t) {
      if (cut.tracks.visible(t, i)) {
        EXPECT_EQ(cut.tracks.at(t, i), whole.tracks.at(t, i)) << "the other draws do not move";
      } else {
        ++hidden;
        runs += t == 0 || cut.tracks.visible(t - 1, i);
      }
    }
    EXPECT_LE(runs, 1);
    if (hidden > 0) {
      ++gapped;
      EXPECT_GE(hidden, 10);
      EXPECT_LE(hidden, 50);
    }
  }
  EXPECT_EQ(gapped, static_cast<int>(std::lround(0.3 * cut.tracks.num_points())));
  EXPECT_EQ(cut.truth.settings["noise"]["dropout"], 0.3);
  // The CSV keeps the gaps.
  EXPECT_EQ(parse_trajectories_csv(trajectories_to_csv(cut.tracks), "c").seen, cut.tracks.seen);
}

TEST(Synth, LifeCutsEachPointsTrackIntoConsecutiveTracksOfItsTruth) {
  SynthOptions o = options("human", 3, 300);
  o.features.sigma = 0.5;
  o.features.dropout = 0.2;
  const SynthOutput whole = generate(o);
  o.features.life = 40;
  const SynthOutput cut = generate(o);
  ASSERT_EQ(cut.truth.points.size(), static_cast<size_t>(cut.tracks.num_points()));
  // Each new track is one run of one point's frames, in order of point and time; together they
  // are that point's seen frames, each once, with its positions and truth.
  int point = 0, next = 0, lengths = 0;
  for (int i = 0; i < cut.tracks.num_points(); ++i) {
    ASSERT_EQ(cut.tracks.point_ids[i], i);
    int first = -1, last = -1;
    for (int t = 0; t < cut.tracks.num_frames; ++t) {
      if (!cut.tracks.visible(t, i)) continue;
      if (first < 0) first = t;
      last = t;
    }
    ASSERT_GE(first, 0) << "a track seen in no frame";
    if (first < next) ++point, next = 0;  // the next point's first track
    ASSERT_LT(point, whole.tracks.num_points());
    for (int t = next; t < first; ++t) EXPECT_FALSE(whole.tracks.visible(t, point)) << "a frame left out";
    for (int t = first; t <= last; ++t) {
      EXPECT_EQ(cut.tracks.visible(t, i), whole.tracks.visible(t, point));
      if (whole.tracks.visible(t, point)) {
        EXPECT_EQ(cut.tracks.at(t, i), whole.tracks.at(t, point));
      }
    }
    EXPECT_EQ(cut.truth.points[i].part, whole.truth.points[point].part);
    EXPECT_EQ(cut.truth.points[i].kind, whole.truth.points[point].kind);
    lengths += last - first + 1;
    next = last + 1;
  }
  EXPECT_EQ(point, whole.tracks.num_points() - 1);
  // The lengths are exponential of mean 40 frames, cut at the sequence's end.
  const double mean = static_cast<double>(lengths) / cut.tracks.num_points();
  EXPECT_GT(mean, 25);
  EXPECT_LT(mean, 45);
  EXPECT_GT(cut.tracks.num_points(), 4 * whole.tracks.num_points());
  EXPECT_EQ(cut.truth.settings["noise"]["life"], 40);
}

TEST(Synth, TruthJsonRoundTrips) {
  const Truth t = generate(options("two-objects", 3, 40)).truth;
  const std::string text = truth_to_json(t).dump();
  EXPECT_EQ(truth_to_json(parse_truth_json(text, "t")).dump(), text);
}

TEST(Synth, BadOptionsAndScenesAreRefused) {
  auto expect_error = [](const SynthOptions& o, const std::string& needle) {
    try {
      generate(o);
      FAIL() << "expected an error containing " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(options("octopus", 1), "scene: expected one of chain, finger, human, two-objects, random, got \"octopus\"");
  SynthOptions o = options("chain", 1);
  o.params = {{"links", 9}};
  expect_error(o, "parameter links must be an integer in [2, 8], got 9");
  o.params = {{"links", 2.5}};
  expect_error(o, "parameter links must be an integer");
  o.params = {{"legs", 1}};
  expect_error(o, "scene chain has no parameter 'legs'");
  o = options("chain", 1);
  o.features.sigma = -1;
  expect_error(o, "sigma: must be in [0, 50], got -1");
  o = options("chain", 1, 1);
  expect_error(o, "frames: must be in [2, 100000], got 1");
}

// The extraction library (default settings) on a noisy Box2D chain: three parts and both
// joints, each within 3 px of Box2D's joint (mean over frames), for every seed tried. With the
// paper's settings this held for 7 of 12 seeds when written (the others split off a bridging
// part or merged two links); results/sweep_noise.md measures both.
TEST(SynthEndToEnd, NoisyThreeLinkChainGivesThreePartsAndBothJoints) {
  const ExtractOptions defaults;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    SynthOptions o = options("chain", seed, 300);
    o.features.sigma = 0.5;
    o.features.elastic = 1;
    const SynthOutput data = generate(o);
    const Model model = extract(data.tracks, defaults);
    ASSERT_EQ(model.parts.size(), 3u);
    ASSERT_EQ(model.joints.size(), 2u);
    std::vector<int> link_of_part;
    for (const ModelPart& part : model.parts) {
      std::map<int, int> votes;
      for (int id : part.points) ++votes[data.truth.points[id].part];
      link_of_part.push_back(std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                               return a.second < b.second;
                             })->first);
    }
    for (const TruthJoint& truth : data.truth.joints) {
      const ModelJoint* found = nullptr;
      for (const ModelJoint& j : model.joints) {
        const std::set<int> links = {link_of_part[j.parts[0]], link_of_part[j.parts[1]]};
        if (links == std::set<int>(truth.parts.begin(), truth.parts.end())) found = &j;
      }
      ASSERT_NE(found, nullptr) << "joint " << truth.parts[0] << "-" << truth.parts[1] << " not found";
      double mean = 0;
      for (int t = 0; t < o.frames; ++t) mean += (found->track[t] - truth.track[t]).norm() / o.frames;
      EXPECT_LT(mean, 3.0);
    }
  }
}

}  // namespace
}  // namespace armature::synth
