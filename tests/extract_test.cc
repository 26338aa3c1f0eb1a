// End-to-end: scenes with analytic truth through the whole pipeline.
#include "armature/extract.h"

#include "armature/model_json.h"
#include "armature/trajectories_io.h"
#include "armature/eval/hopkins.h"
#include "armature/eval/score.h"
#include "armature/synth/analytic.h"
#include "armature/synth/generate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace armature {
namespace {

using synth::ChainSceneOptions;
using synth::Scene;

// The true link of each found part, by majority of its points; fails on a part that mixes links.
std::vector<int> true_link_of_parts(const Model& model, const Scene& scene) {
  std::vector<int> out;
  for (const ModelPart& part : model.parts) {
    std::set<int> links;
    for (int id : part.points) links.insert(scene.part_of_point[id]);
    EXPECT_EQ(links.size(), 1u) << "part " << part.id << " mixes links";
    out.push_back(*links.begin());
  }
  return out;
}

// Max over frames of the distance between a found joint's track and a true one.
double track_error(const ModelJoint& joint, const std::vector<Eigen::Vector2d>& truth) {
  double worst = 0;
  for (size_t t = 0; t < truth.size(); ++t) {
    worst = std::max(worst, (joint.track[t] - truth[t]).norm());
  }
  return worst;
}

// The scene tests run with the paper's settings and with the defaults.
class ExtractBoth : public ::testing::TestWithParam<bool> {
 protected:
  ExtractOptions options() const { return GetParam() ? ExtractOptions::paper() : ExtractOptions{}; }
};

INSTANTIATE_TEST_SUITE_P(Settings, ExtractBoth, ::testing::Values(true, false),
                         [](const auto& p) { return p.param ? "paper" : "defaults"; });

TEST_P(ExtractBoth, TwoHingedRectanglesNoNoise) {
  const Scene scene = synth::make_chain(synth::chain_options(2));
  const Model model = extract(scene.tracks, options());
  ASSERT_EQ(model.parts.size(), 2u);
  ASSERT_EQ(model.joints.size(), 1u);
  EXPECT_TRUE(model.unassigned.empty());
  const std::vector<int> links = true_link_of_parts(model, scene);
  EXPECT_NE(links[0], links[1]);
  size_t labelled = 0;
  for (const ModelPart& part : model.parts) labelled += part.points.size();
  EXPECT_EQ(labelled, scene.part_of_point.size());

  const ModelJoint& joint = model.joints[0];
  EXPECT_LT(joint.inaccuracy, 1e-6);
  ASSERT_EQ(joint.track.size(), static_cast<size_t>(scene.tracks.num_frames));
  EXPECT_LT(track_error(joint, scene.joint_tracks[0]), 1e-6);
  ASSERT_EQ(model.tree.size(), 1u);
  EXPECT_EQ(std::set<int>(model.tree[0].begin(), model.tree[0].end()), (std::set<int>{0, 1}));
}

TEST_P(ExtractBoth, ThreeLinkChainGivesTheChain) {
  const Scene scene = synth::make_chain(synth::chain_options(3));
  const Model model = extract(scene.tracks, options());
  ASSERT_EQ(model.parts.size(), 3u);
  ASSERT_EQ(model.joints.size(), 2u);
  const std::vector<int> links = true_link_of_parts(model, scene);
  EXPECT_EQ(std::set<int>(links.begin(), links.end()), (std::set<int>{0, 1, 2}));

  // Each found joint sits on the true hinge between the links its parts stand for.
  for (const ModelJoint& joint : model.joints) {
    const int a = links[joint.parts[0]], b = links[joint.parts[1]];
    ASSERT_EQ(std::abs(a - b), 1) << "joint between non-adjacent links " << a << ", " << b;
    EXPECT_LT(track_error(joint, scene.joint_tracks[std::min(a, b)]), 1e-6);
  }
  // The tree is the chain: link 1 is joined to both ends.
  ASSERT_EQ(model.tree.size(), 2u);
  std::set<std::set<int>> tree_links;
  for (const auto& [parent, child] : model.tree) tree_links.insert({links[parent], links[child]});
  EXPECT_EQ(tree_links, (std::set<std::set<int>>{{0, 1}, {1, 2}}));
}

TEST_P(ExtractBoth, NoisyChainStillFindsBothJointsNearTheTruth) {
  ChainSceneOptions o;
  o.links = 3;
  o.sigma = 0.5;
  o.seed = 11;
  const Scene scene = synth::make_chain(o);
  const Model model = extract(scene.tracks, options());
  ASSERT_EQ(model.joints.size(), 2u);
  const std::vector<int> links = true_link_of_parts(model, scene);
  for (const ModelJoint& joint : model.joints) {
    const int a = links[joint.parts[0]], b = links[joint.parts[1]];
    ASSERT_EQ(std::abs(a - b), 1);
    EXPECT_LT(track_error(joint, scene.joint_tracks[std::min(a, b)]), 3.0);
  }
}

TEST_P(ExtractBoth, UnrelatedObjectsAreSeparatedAndNotJoined) {
  const Scene scene = synth::make_spinner_and_slider(80);
  const Model model = extract(scene.tracks, options());
  EXPECT_EQ(model.num_objects, 2);
  ASSERT_EQ(model.parts.size(), 2u);
  EXPECT_NE(model.parts[0].object, model.parts[1].object);
  const std::vector<int> links = true_link_of_parts(model, scene);
  EXPECT_NE(links[0], links[1]);
  EXPECT_TRUE(model.joints.empty());
  EXPECT_TRUE(model.tree.empty());
  // The triangles between the two objects are separating: neither part holds one.
  size_t in_parts = 0;
  for (const ModelPart& part : model.parts) in_parts += part.triangles.size();
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  EXPECT_LT(in_parts, tri.triangles.size());
}

TEST_P(ExtractBoth, IncompleteTracksJoinTheirLinksOrAreLeftOut) {
  // A 3-link chain with every fifth track cut short. Parts and joints are those of the complete
  // tracks alone; the paper leaves the cut tracks out, the default gives each the link it is on.
  const Scene scene = synth::make_chain(synth::chain_options(3));
  Trajectories cut = scene.tracks;
  cut.seen.assign(cut.p_image.size(), 1);
  std::vector<int> cut_ids;
  for (int i = 0; i < cut.num_points(); i += 5) {
    const int from = 10 + (7 * i) % (cut.num_frames - 10);
    for (int t = from; t < cut.num_frames; ++t) {
      cut.seen[static_cast<size_t>(i) * cut.num_frames + t] = 0;
      cut.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
    }
    cut_ids.push_back(cut.point_ids[i]);
  }
  const Model model = extract(cut, options());
  EXPECT_EQ(model.incomplete, cut_ids);
  EXPECT_EQ(model.num_points, cut.num_points());
  // Given up to it (no copy of the complete tracks), the same model; what is left is the
  // complete tracks, in order.
  Trajectories given = cut;
  const Model moved = extract(std::move(given), options());
  EXPECT_EQ(model_to_json(moved, false), model_to_json(model, false));
  const Trajectories complete = complete_tracks(cut);
  EXPECT_EQ(given.point_ids, complete.point_ids);
  EXPECT_TRUE(given.complete());
  EXPECT_EQ(given.p_image, complete.p_image);
  // Parts and joints are found from the complete tracks, so each is seen in every frame.
  const std::vector<std::array<int, 2>> every = {{0, cut.num_frames - 1}};
  for (const ModelPart& part : model.parts) EXPECT_EQ(part.seen, every);
  for (const ModelJoint& joint : model.joints) EXPECT_EQ(joint.seen, every);
  EXPECT_EQ(parse_model_json(model_to_json(model, false).dump(), "m").incomplete, cut_ids);
  // The same joints as from the complete tracks alone: with the default, the frames of the parts
  // that took cut tracks are refitted to them too, which on exact data moves nothing but rounding.
  const Model alone = extract(complete_tracks(cut), options());
  ASSERT_EQ(model.parts.size(), alone.parts.size());
  ASSERT_EQ(model.joints.size(), 2u);
  ASSERT_EQ(alone.joints.size(), 2u);
  for (size_t k = 0; k < model.joints.size(); ++k) {
    EXPECT_EQ(model.joints[k].parts, alone.joints[k].parts);
    EXPECT_LT(model.joints[k].inaccuracy, 1e-9);
    ASSERT_EQ(model.joints[k].track.size(), alone.joints[k].track.size());
    for (size_t t = 0; t < model.joints[k].track.size(); ++t) {
      EXPECT_LT((model.joints[k].track[t] - alone.joints[k].track[t]).norm(), 1e-6)
          << "joint " << k << " frame " << t;
    }
  }
  const std::vector<int> links = true_link_of_parts(model, scene);  // fails on a part that mixes links
  int assigned = 0;
  for (size_t p = 0; p < model.parts.size(); ++p) {
    for (int id : model.parts[p].points) {
      const bool was_cut = std::binary_search(cut_ids.begin(), cut_ids.end(), id);
      assigned += was_cut;
      EXPECT_TRUE(was_cut || std::binary_search(alone.parts[p].points.begin(), alone.parts[p].points.end(), id));
    }
  }
  if (GetParam()) {  // the paper
    EXPECT_EQ(assigned, 0);
  } else {
    EXPECT_EQ(assigned, static_cast<int>(cut_ids.size())) << "each noiseless cut track fits its link alone";
  }
}

// The chain's tracks, each seen only over `life` frames: a third from the first frame, a third
// up to the last, the others from starts spread between. No track is seen in every frame.
Trajectories windowed(const Trajectories& tracks, int life) {
  Trajectories out = tracks;
  out.seen.assign(out.p_image.size(), 0);
  const int span = tracks.num_frames - life + 1;
  for (int i = 0; i < out.num_points(); ++i) {
    const int from = i % 3 == 0 ? 0 : i % 3 == 1 ? span - 1 : (13 * i) % span;
    for (int t = 0; t < out.num_frames; ++t) {
      const bool seen = t >= from && t < from + life;
      out.seen[static_cast<size_t>(i) * out.num_frames + t] = seen;
      if (!seen) out.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
    }
  }
  return out;
}

TEST(Extract, TracksThatNoFrameSeesAllGiveEveryPartAndJointInEveryFrame) {
  // A noiseless 3-link chain whose tracks each live 60 of 100 frames. The stages run on the
  // block of frames with the most complete point·frames; the other tracks carry the parts'
  // frames to every frame, and the joints are exact in each.
  const Scene scene = synth::make_chain(synth::chain_options(3));
  const Trajectories cut = windowed(scene.tracks, 60);
  ASSERT_EQ(complete_tracks(cut).num_points(), 0);
  // The block is the largest count × length of every interval's complete tracks, counted here
  // one interval at a time.
  const std::array<int, 2> block = complete_block(cut);
  int64_t best = 0;
  std::array<int, 2> argmax{};
  for (int a = 0; a < cut.num_frames; ++a) {
    for (int b = cut.num_frames - 1; b > a; --b) {
      int64_t count = 0;
      for (int i = 0; i < cut.num_points(); ++i) {
        bool all = true;
        for (int t = a; t <= b && all; ++t) all = cut.visible(t, i);
        count += all;
      }
      if (count >= 3 && count * (b - a + 1) > best) best = count * (b - a + 1), argmax = {a, b};
    }
  }
  EXPECT_EQ(block, argmax);
  EXPECT_LT(block[1] - block[0] + 1, cut.num_frames);
  const Model model = extract(cut, {});
  EXPECT_EQ(model.block, std::vector<int>({block[0], block[1]}));
  EXPECT_EQ(model.incomplete.size(), static_cast<size_t>(cut.num_points()));
  ASSERT_EQ(model.parts.size(), 3u);
  ASSERT_EQ(model.joints.size(), 2u);
  EXPECT_TRUE(model.unassigned.empty()) << model.unassigned.size() << " unassigned";
  const std::vector<int> links = true_link_of_parts(model, scene);  // fails on a part that mixes links
  const std::vector<std::array<int, 2>> every = {{0, cut.num_frames - 1}};
  for (const ModelPart& part : model.parts) EXPECT_EQ(part.seen, every) << "part " << part.id;
  for (const ModelJoint& joint : model.joints) {
    EXPECT_EQ(joint.seen, every);
    const int hinge = std::min(links[joint.parts[0]], links[joint.parts[1]]);
    ASSERT_EQ(std::abs(links[joint.parts[0]] - links[joint.parts[1]]), 1);
    EXPECT_LT(track_error(joint, scene.joint_tracks[hinge]), 1e-6) << "hinge " << hinge;
  }
  // The model reads back; the moved input gives the same; threads do not change it.
  EXPECT_EQ(model_to_json(parse_model_json(model_to_json(model, false).dump(), "m"), false), model_to_json(model, false));
  Trajectories given = cut;
  EXPECT_EQ(model_to_json(extract(std::move(given), {}), false), model_to_json(model, false));
  ExtractOptions one;
  one.num_threads = 1;
  ExtractOptions two;
  two.num_threads = 2;
  EXPECT_EQ(model_to_json(extract(cut, one), false).dump(), model_to_json(extract(cut, two), false).dump());
  // The paper uses the tracks seen in every frame only: there are none.
  try {
    extract(cut, ExtractOptions::paper());
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0 of " + std::to_string(cut.num_points()) + " tracks are seen in every frame"),
              std::string::npos)
        << e.what();
  }
}

TEST(Extract, APartsFramesEndWhereItsTracksDo) {
  // The same chain with the last link unseen from frame 70 on (it leaves the picture): its part
  // and its joint are seen up to frame 69, and the joint's track is null in the model after.
  const Scene scene = synth::make_chain(synth::chain_options(3));
  Trajectories cut = windowed(scene.tracks, 60);
  for (int i = 0; i < cut.num_points(); ++i) {
    if (scene.part_of_point[i] != 2) continue;
    for (int t = 70; t < cut.num_frames; ++t) {
      cut.seen[static_cast<size_t>(i) * cut.num_frames + t] = 0;
      cut.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
    }
  }
  const Model model = extract(cut, {});
  ASSERT_EQ(model.parts.size(), 3u);
  ASSERT_EQ(model.joints.size(), 2u);
  const std::vector<int> links = true_link_of_parts(model, scene);
  const std::vector<std::array<int, 2>> every = {{0, cut.num_frames - 1}}, until = {{0, 69}};
  for (const ModelPart& part : model.parts) EXPECT_EQ(part.seen, links[part.id] == 2 ? until : every);
  for (const ModelJoint& joint : model.joints) {
    const int hinge = std::min(links[joint.parts[0]], links[joint.parts[1]]);
    EXPECT_EQ(joint.seen, hinge == 1 ? until : every);
    for (int t = 0; t < cut.num_frames; ++t) {
      if (hinge == 1 && t >= 70) {
        EXPECT_FALSE(joint.track[t].allFinite()) << "frame " << t;
      } else {
        EXPECT_LT((joint.track[t] - scene.joint_tracks[hinge][t]).norm(), 1e-6) << "hinge " << hinge << " frame " << t;
      }
    }
  }
  const nlohmann::ordered_json j = model_to_json(model, false);
  for (const auto& joint : j["joints"]) {
    if (joint["seen"] == nlohmann::ordered_json(until)) {
      EXPECT_TRUE(joint["track"][70].is_null());
    }
  }
  EXPECT_EQ(model_to_json(parse_model_json(j.dump(), "m"), false), j);
  // A null where the joint is seen, or a position where it is not, is refused.
  nlohmann::ordered_json bad = j;
  for (auto& joint : bad["joints"]) joint["track"][50] = nullptr;
  try {
    parse_model_json(bad.dump(), "m.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("track[50]: expected a position"), std::string::npos) << e.what();
  }
}

TEST(Extract, APartIsSeenWhereItHasAFrameNotWhereItsLabelledPointsAre) {
  // The paper's parts are framed by their triangles' vertices; on Hopkins' `head` some keep one
  // labelled point or none (their vertices are labelled with other parts). Each is still framed
  // in every frame, so it and its joints are seen in every frame, and the JSON says so.
  const HopkinsMat head = read_hopkins_mat(ARMATURE_SOURCE_DIR "/tests/data/hopkins155/head/head_truth.mat");
  const Model model = extract(head.tracks, ExtractOptions::paper());
  const std::vector<std::array<int, 2>> every = {{0, model.frames - 1}};
  int few = 0;
  for (const ModelPart& part : model.parts) {
    few += part.points.size() < 2;
    EXPECT_EQ(part.seen, every) << "part " << part.id << " of " << part.points.size() << " points";
  }
  EXPECT_GT(few, 0);
  ASSERT_FALSE(model.joints.empty());
  for (const ModelJoint& joint : model.joints) {
    EXPECT_EQ(joint.seen, every);
    for (const Eigen::Vector2d& at : joint.track) EXPECT_TRUE(at.allFinite());
  }
  const nlohmann::ordered_json j = model_to_json(model, false);
  for (const auto& part : j["parts"]) EXPECT_EQ(part["seen"], nlohmann::ordered_json(every));
  EXPECT_EQ(model_to_json(parse_model_json(j.dump(), "m"), false), j);
}

// The model of a shipped Hopkins sequence (tests/data/FOLDER/NAME) of `groups` motion groups
// with `options`, told them when `told` > 0, into `model`, scored against its labels.
eval::Metrics hopkins_model(const std::string& folder, const std::string& name, int groups,
                            const ExtractOptions& options, int told, Model* model) {
  const HopkinsMat mat =
      read_hopkins_mat(ARMATURE_SOURCE_DIR "/tests/data/" + folder + "/" + name + "/" + name + "_truth.mat");
  EXPECT_EQ(mat.groups, groups);
  *model = extract(mat.tracks, options, told);
  return eval::score(eval::hopkins_truth(mat, name), *model);
}

// The default's model so, told its groups or not; `parts` (if not null) its number of parts.
eval::Metrics hopkins_default(const std::string& folder, const std::string& name, int groups, bool told,
                              size_t* parts) {
  Model model;
  const eval::Metrics m = hopkins_model(folder, name, groups, {}, told ? groups : 0, &model);
  if (parts) *parts = model.parts.size();
  return m;
}

// Told its number of groups, the default labels every point, into that many parts, at most
// `most` of them misclassified.
void expect_told(const std::string& folder, const std::string& name, int groups, double most) {
  SCOPED_TRACE(name);
  size_t parts = 0;
  const eval::Metrics m = hopkins_default(folder, name, groups, true, &parts);
  EXPECT_EQ(parts, static_cast<size_t>(groups));
  EXPECT_LE(m.grouping.misclassification, most);
  EXPECT_EQ(m.grouping.unassigned, 0);
}

TEST(Extract, ToldTheNumberOfGroupsTheGroupingThatExplainsThePointsBestStands) {
  // Told K, stage 5b's merging is greedy, and an early merge across two bodies is not undone.
  // It runs from nine scales and keeps the grouping that explains the points best. On Hopkins'
  // two_cranes, told three groups, the default scale alone misclassifies 33.0 % of the points;
  // the grouping kept, 17.0 %.
  expect_told("hopkins155", "two_cranes", 3, 0.20);
}

TEST(Extract, ToldTheKernelsGroupingStandsWhereTheMergingMissedIt) {
  // The merging is greedy in the planar residual. On Hopkins' two_cranes_g12 told two, the best
  // merged grouping misclassifies 4.2 % of the points, and the kernel's, which it charges more
  // under the affine model, leaves less planar residual and stands: 0.0 %. On 1R2RCT_B_g13 the
  // kernel's grouping stood already, and step 2e, moving one point at a time at the planar
  // noise, took it from 0.0 to 1.5 %; it runs on merged groupings only.
  expect_told("hopkins155", "two_cranes_g12", 2, 0.005);
  expect_told("hopkins155-checkerboard", "1R2RCT_B_g13", 2, 0.005);
}

// hopkins_model told its number of groups under the affine model, on `threads` threads.
eval::Metrics affine_told(const std::string& folder, const std::string& name, int groups, int threads, Model* model) {
  ExtractOptions affine;
  affine.motion.model = MotionModel::kAffine;
  affine.num_threads = threads;
  return hopkins_model(folder, name, groups, affine, groups, model);
}

TEST(Extract, ToldUnderTheAffineModelTheOrderedResidualKernelGroupsThePoints) {
  // Told K under the affine model, stage 5b's grouping is the ordered residual kernel's
  // (ordered_residuals.h), not merged pieces: on Hopkins' two_cranes_g13, 0.0 % misclassified; on
  // two_cranes, three groups, 3.2 %, where the default (planar) told keeps a merged grouping,
  // 10.6 %. The model does not depend on the thread count.
  for (const auto& [name, groups, most] : {std::tuple<const char*, int, double>{"two_cranes_g13", 2, 0.01},
                                           {"two_cranes", 3, 0.05}}) {
    SCOPED_TRACE(name);
    Model model, on_two;
    const eval::Metrics m = affine_told("hopkins155", name, groups, 1, &model);
    EXPECT_EQ(model.parts.size(), static_cast<size_t>(groups));
    EXPECT_LE(m.grouping.misclassification, most);
    EXPECT_EQ(m.grouping.unassigned, 0);
    affine_told("hopkins155", name, groups, 2, &on_two);
    EXPECT_EQ(model_to_json(on_two, false), model_to_json(model, false));
  }
}

TEST(Extract, TheKernelsRefinementStandsWhereItsGroupsLieCloserToRigidBodies) {
  // Hopkins' 2R3RTC_g13 told two under the affine model: the kernel's spectral labels misclassify
  // 0.3 % of the points, and k-subspaces at dimension 4 from them 42.3 %: one group's fourth
  // dimension takes in the other body's points. About subspaces of dimension 3, a rigid body's,
  // the spectral labels' groups lie closer, and they stand.
  Model model;
  const eval::Metrics m = affine_told("hopkins155-checkerboard", "2R3RTC_g13", 2, 2, &model);
  EXPECT_EQ(model.parts.size(), 2u);
  EXPECT_LE(m.grouping.misclassification, 0.01);
  EXPECT_EQ(m.grouping.unassigned, 0);
}

// A simulated scene as the robustness sweep draws it (spacing 1.5 px), σ 0.5 px.
synth::SynthOptions sweep_scene(const std::string& scene, uint64_t seed, double elastic) {
  synth::SynthOptions o;
  o.scene = scene;
  o.seed = seed;
  o.features.spacing = 1.5;
  o.features.sigma = 0.5;
  o.features.elastic = elastic;
  return o;
}

TEST(Extract, ToldMoreGroupsThanTheKernelCanFitTheMergingGroupsThePoints) {
  // A random tree of five links at density 2 (20 points, a sweep of results/methods) told its 5
  // groups under the affine model: the kernel's groups have about four points each, no more than
  // an affine subspace of dimension 4 holds exactly, so its refinement leaves every point without
  // a group (once read out of bounds), and stage 5b groups by merging pieces instead. Every
  // point of the model is one of the scene's, in one part; the same on 1 and 2 threads.
  synth::SynthOptions o = sweep_scene("random", 3, 1);
  o.features.density = 2;
  const synth::SynthOutput data = synth::generate(o);
  const int n = data.tracks.num_points();
  ASSERT_EQ(n, 20);
  ExtractOptions affine;
  affine.motion.model = MotionModel::kAffine;
  affine.num_threads = 1;
  const Model model = extract(data.tracks, affine, 5);
  EXPECT_GE(model.parts.size(), 1u);
  EXPECT_LE(model.parts.size(), 5u);
  std::set<int> seen;
  for (const ModelPart& part : model.parts) {
    for (int id : part.points) {
      EXPECT_TRUE(id >= 0 && id < n) << id;
      EXPECT_TRUE(seen.insert(id).second) << id;
    }
  }
  affine.num_threads = 2;
  EXPECT_EQ(model_to_json(extract(data.tracks, affine, 5), false), model_to_json(model, false));
}

TEST(Extract, ToldTheNumberOfGroupsEachGroupIsChargedForTheDimensionsItsFitTakes) {
  // Of the nine groupings, the one of least total affine residual on Hopkins' 2T3RCRT_g13 (two
  // checkerboard objects, told two) misclassifies 34.5 % of the points: a third dimension of one
  // group's fit soaks up the other body's points. Each group charged, per dimension its fit
  // takes, what that dimension takes from pure noise of the measured scale, the labels' grouping
  // (0.2 %) is the one kept.
  expect_told("hopkins155-checkerboard", "2T3RCRT_g13", 2, 0.01);
}

TEST(Extract, ToldTheNumberOfGroupsPointsGoToTheSubspaceThatExplainsThem) {
  // Hopkins' two_cranes told three groups: step 2c assigns each point once, to the group whose
  // fit to the points of its merged parts explains it best, and in the grouping kept 16 of the
  // 94 points are in another group's part. Step 2e, refitting each part's subspace to the points
  // it gains and loses until none moves, takes 6 of them back.
  expect_told("hopkins155", "two_cranes", 3, 11.0 / 94);
}

// A scene as the sweeps draw it (a chain of 4 links; by default of rigid links, no elastic
// field) at `amplitude` times the joints' usual swing, extracted with the defaults and scored.
struct SwungScene {
  eval::Metrics metrics;
  size_t found_parts = 0, true_parts = 0;
};
SwungScene swung_scene(const std::string& scene, uint64_t seed, double amplitude, double elastic = 0) {
  synth::SynthOptions o = sweep_scene(scene, seed, elastic);
  if (scene == "chain") o.params = {{"links", 4}};
  o.simulation.amplitude = amplitude;
  const synth::SynthOutput data = synth::generate(o);
  const Model model = extract(data.tracks, ExtractOptions{});
  return {eval::score(data.truth, model), model.parts.size(), data.truth.parts.size()};
}

TEST(Extract, APyramidPartAcrossHingesIsSplitWhereTwoRigidMotionsExplainIt) {
  // A four-link chain of rigid links (no elastic field) whose joints swing a quarter of their
  // usual amplitude: the hinged links move apart by about six times the tracker's noise, but
  // the pyramid takes the whole chain as one part, whose fit measures s at several times that
  // noise, and the rounds kept it whole (75 % of the points misclassified, 1 part). Step 0b
  // splits it where two rigid motions explain its halves within the local noise of the
  // triangles, and again, before s is measured: every link is a part of its own.
  const SwungScene r = swung_scene("chain", 2, 0.25);
  EXPECT_EQ(r.found_parts, 4u);
  EXPECT_LE(r.metrics.grouping.misclassification, 0.01);
  EXPECT_EQ(r.metrics.joints.matched, 3);
}

TEST(Extract, APyramidPartAcrossAHingeTurningByLessThanTheNoiseScaleIsSplit) {
  // The finger (seed 4) of rigid links at a quarter of the joints' usual swing: hinged links
  // move apart by less than merge_scale times the halves' own residual, and step 0b kept the
  // pyramid's parts across them whole (46.8 % misclassified: checked). Their pieces' excess is
  // still far more than white noise gives two pieces of one body, √(1.5 / h) w, and step 0b
  // splits at step 1b's pair scale: every link a part.
  const SwungScene r = swung_scene("finger", 4, 0.25);
  EXPECT_EQ(r.found_parts, r.true_parts);
  EXPECT_LE(r.metrics.grouping.misclassification, 0.01);
}

TEST(Extract, TwoLinksThatStep0bPartedAreNotMergedAgainAtTheirMergedResidual) {
  // A 4-link chain (seed 1) of rigid links at a tenth of the joints' usual swing: step 0b parts
  // the pyramid's part over all four at the pair scale, the first rounds merge them two by two at
  // merge_scale · s, and step 1b took e from those merged parts' residual (1.31 px, w 1.00), at
  // which it merged them again (2 parts, 50 % misclassified: checked). Measured as step 0b would
  // split them, e is 0 and every link a part.
  const SwungScene r = swung_scene("chain", 1, 0.1);
  EXPECT_EQ(r.found_parts, 4u);
  EXPECT_LE(r.metrics.grouping.misclassification, 0.01);
}

TEST(Extract, APyramidPartAcrossAHingeTurningByLessThanTheElasticResidualIsSplitAtTheHinge) {
  // The human (seed 2, elastic 1) at half the joints' usual swing: the pyramid takes torso and
  // head as one part (83 points), whose halves move apart by 2.0 times their own residual,
  // under the 3 of step 0b's test, and the elastic field sets every scale above their turn
  // (10.9 % misclassified, 9 parts: checked). Their relative motion is a turn about one point
  // (hinge ratio 0.11, halves of one link 0.4–0.9): the part is split, every link a part.
  const SwungScene r = swung_scene("human", 2, 0.5, 1);
  EXPECT_EQ(r.found_parts, r.true_parts);
  EXPECT_LE(r.metrics.grouping.misclassification, 0.01);
}

// A scene as the noise sweep draws it (the simulator's spacing), elastic 1, at tracker noise
// `sigma`, extracted with the defaults and scored.
struct NoisyScene {
  Model model;
  eval::Metrics metrics;
  size_t true_parts = 0, true_joints = 0;
};
NoisyScene noisy_scene(const std::string& scene, uint64_t seed, double sigma) {
  synth::SynthOptions o;
  o.scene = scene;
  o.seed = seed;
  o.features.sigma = sigma;
  o.features.elastic = 1;
  const synth::SynthOutput data = synth::generate(o);
  NoisyScene r;
  r.model = extract(data.tracks, ExtractOptions{});
  r.metrics = eval::score(data.truth, r.model);
  r.true_parts = data.truth.parts.size();
  r.true_joints = data.truth.joints.size();
  return r;
}

TEST(Extract, UnderWhiteTrackerNoisePiecesOfOneBodyAreJudgedAtTheirSize) {
  // The human at σ 2 px (elastic 1, seed 1): tracker noise is most of s (3.4 px), and the test
  // d ≤ merge_scale · s merged links whose hinges turn by less than that (23.9 % misclassified,
  // 8 parts for 10: checked). Under white noise two pieces of one body move apart by about
  // √(1.5 / h) w, and step 1b's rounds test each pair at that scale (with the elastic part of s
  // added): every link a part (6.5 %).
  const NoisyScene r = noisy_scene("human", 1, 2);
  EXPECT_EQ(r.model.parts.size(), 10u);
  EXPECT_LE(r.metrics.grouping.misclassification, 0.08);
}

TEST(Extract, LinksThatTurnAboutTheirJointAreNotMergedWhereNoiseHidesTheTurn) {
  // A random tree (seed 7) at σ 4 px, elastic 1: tracker noise sets s so high that the excess
  // of hinged links is within merge_scale · s, and the rounds merged them (33.6 % misclassified:
  // checked). Their relative motion is a turn about one point, which noise is not: merging
  // stops there, and every link is a part with its joint.
  const NoisyScene r = noisy_scene("random", 7, 4);
  EXPECT_EQ(r.model.parts.size(), r.true_parts);
  EXPECT_LE(r.metrics.grouping.misclassification, 0.05);
  EXPECT_EQ(r.metrics.joints.matched, static_cast<int>(r.true_joints));
}

TEST(Extract, ToldTheKernelsGroupingIsOneMoreCandidate) {
  // Hopkins' two_cranes_g13 told two groups: of the nine merging starts' groupings, the one the
  // charged cost keeps mixes the two cranes (42.9 % of the points misclassified). The ordered
  // residual kernel's grouping, one more candidate, explains the points better under the same
  // cost, and it stands. Step 0b keeps it so: two planar rigid motions would divide one of the
  // pyramid's parts of a crane turning in depth (35.1 % misclassified told, when split), but one
  // affine subspace explains that part within a quarter of the local noise: it is not split.
  expect_told("hopkins155", "two_cranes_g13", 2, 0.01);
}

TEST(Extract, PiecesOfABodyTurningInDepthAreOnePart) {
  // Hopkins' arm (two groups, not told): no planar rigid motion explains the forearm turning in
  // depth, and the rounds of stage 5b leave it in pieces (36.4 % misclassified); under an affine
  // camera the pieces lie in one subspace of no more dimensions than each, and step 2d merges
  // them.
  size_t parts = 0;
  const eval::Metrics m = hopkins_default("hopkins155", "arm", 2, false, &parts);
  EXPECT_EQ(parts, 2u);
  EXPECT_LE(m.grouping.misclassification, 0.05);
}

TEST(Extract, PointsGoToThePartWhoseSubspaceExplainsThem) {
  // Hopkins' head (two groups, 99 points, not told): near the boundary between the head and
  // the body, the planar rigid motion of the wrong part fits some points better than their
  // own part's, which turns in depth: after step 2d, 9 points were misclassified, 5 of them
  // mixed into the other group's part and 4 split off into a fragment. Each part's affine
  // subspace explains its own points better than its neighbours' do, and step 2e moves 4 of
  // the 5 back.
  size_t parts = 0;
  const eval::Metrics m = hopkins_default("hopkins155", "head", 2, false, &parts);
  EXPECT_LE(m.grouping.mixed, 1.5 / 99);
  EXPECT_LE(m.grouping.misclassification, 5.5 / 99);
}

TEST(Extract, SmallPiecesAndLoosePointsJoinTheSubspaceThatExplainsThem) {
  // Hopkins' 1R2RC_g23 (two checkerboard objects, not told): one of them turns in depth, and the
  // rounds of stage 5b leave it as a part of 27 points, 30 parts of 2 to 5 points and 19
  // unassigned points (32 parts, 26.5 % misclassified), most too small for a subspace.
  // The large part's subspace explains them about as well as its own points, and step 2f joins
  // them to it.
  size_t parts = 0;
  const eval::Metrics m = hopkins_default("hopkins155-checkerboard", "1R2RC_g23", 2, false, &parts);
  EXPECT_LE(parts, 3u);
  EXPECT_LE(m.grouping.misclassification, 0.05);
}

TEST(Extract, PyramidPartsTheRoundsLeftWithoutABodyAreRestored) {
  // Hopkins' 1R2RCT_B_g13 (two checkerboard objects, 326 points, not told): one of them (61
  // points) turns in depth, and the planar rounds of stage 5b turn all of its points away and
  // re-seed them in pieces of 2 to 3 points, too small for a subspace, so that no step after
  // them has a piece to join them to (15 parts, 17.5 % misclassified). The pyramid's parts on
  // it are restored (step 2d), and after steps 2d to 2f a part of 46 of its points stands (4
  // parts, 4.6 %).
  size_t parts = 0;
  const eval::Metrics m = hopkins_default("hopkins155-checkerboard", "1R2RCT_B_g13", 2, false, &parts);
  EXPECT_LE(parts, 4u);
  EXPECT_LE(m.grouping.misclassification, 0.06);
}

TEST(Extract, TracksOfAFewFramesGoToTheLinkTheyAreOn) {
  // A dense human whose tracks live 150 frames on average (3374 tracks over 300 frames, a few
  // frames to the whole sequence). Over a short track neighbouring links move alike; where it
  // is in their frames decides. Without that, 27 % of the tracks were misclassified (left
  // unassigned); with it 4.5 %, every joint found.
  synth::SynthOptions o;
  o.scene = "human";
  o.frames = 300;
  o.seed = 1;
  o.features.density = 60;
  o.features.spacing = 2;
  o.features.sigma = 0.5;
  o.features.elastic = 1;
  o.features.life = 150;
  const synth::SynthOutput data = synth::generate(o);
  const eval::Metrics m = eval::score(data.truth, extract(data.tracks, {}));
  EXPECT_LE(m.grouping.misclassification, 0.08);
  EXPECT_EQ(m.joints.recall, 1.0);
  EXPECT_EQ(m.joints.precision, 1.0);
}

TEST(Extract, ThirtyPercentDropoutKeepsTheJointsAndTheGrouping) {
  // Issue 14's dropout target, over chain, finger, human and random, 3 seeds each: the joints as
  // found from complete tracks (mean recall >= 0.95, mean error within 1.2x), and the cut tracks
  // back in their parts.
  double recall = 0, error = 0, error_whole = 0, mis = 0, mis_whole = 0;
  int runs = 0;
  for (const char* scene : {"chain", "finger", "human", "random"}) {
    for (uint64_t seed : {1, 2, 3}) {
      synth::SynthOptions o;
      o.scene = scene;
      o.frames = 200;
      o.seed = seed;
      o.features.sigma = 0.5;
      o.features.elastic = 1;
      const synth::SynthOutput whole = synth::generate(o);
      o.features.dropout = 0.3;
      const synth::SynthOutput cut = synth::generate(o);
      const eval::Metrics a = eval::score(whole.truth, extract(whole.tracks, {}));
      const eval::Metrics b = eval::score(cut.truth, extract(cut.tracks, {}));
      recall += b.joints.recall;
      error += b.joints.error_mean;
      error_whole += a.joints.error_mean;
      mis += b.grouping.misclassification;
      mis_whole += a.grouping.misclassification;
      ++runs;
    }
  }
  EXPECT_GE(recall / runs, 0.95);
  EXPECT_LE(error, 1.2 * error_whole);
  EXPECT_LE(mis / runs, mis_whole / runs + 0.01);
}

TEST(Extract, SameInputGivesTheSameModel) {
  ChainSceneOptions o;
  o.links = 3;
  o.sigma = 1.0;
  const Scene scene = synth::make_chain(o);
  const std::string first = model_to_json(extract(scene.tracks, {}), false).dump();
  const std::string second = model_to_json(extract(scene.tracks, {}), false).dump();
  EXPECT_EQ(first, second);
}

TEST(Extract, OneAndTwoThreadsGiveTheSameBytes) {
  for (int links : {3, 8}) {
    ChainSceneOptions o;
    o.links = links;
    o.length = 90;
    o.sigma = 1.0;
    o.seed = 5;
    const Scene scene = synth::make_chain(o);
    for (ExtractOptions options : {ExtractOptions{}, ExtractOptions::paper()}) {
      options.num_threads = 1;
      const std::string one = model_to_json(extract(scene.tracks, options), false).dump();
      options.num_threads = 2;
      const std::string two = model_to_json(extract(scene.tracks, options), false).dump();
      EXPECT_EQ(one, two) << links << " links";
    }
  }
}

TEST(Extract, RejectsInvalidOptionsNamingTheField) {
  const Scene scene = synth::make_chain({});
  ExtractOptions bad;
  bad.filter.max_length_variation = -1;
  bad.verify.max_inaccuracy = 0;
  try {
    extract(scene.tracks, bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("eps_r:"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("eps_v:"), std::string::npos);
  }
}

TEST(Extract, PaperOptionsAreTable1Sequence3AndTheMstPyramid) {
  const ExtractOptions paper = ExtractOptions::paper();
  EXPECT_EQ(paper.filter.max_length_variation, 15.0);
  EXPECT_EQ(paper.hypotheses.min_rotation, 0.4);
  EXPECT_EQ(paper.verify.max_inaccuracy, 20.0);
  EXPECT_EQ(paper.hypotheses.num_windows, 20);
  EXPECT_EQ(paper.pyramid.criterion, MergeCriterion::kMstContrast);
  EXPECT_EQ(paper.pyramid.alpha, 1.0);
  EXPECT_EQ(paper.parts.min_triangles, 1);
  EXPECT_TRUE(paper.validate().empty());
  // The defaults keep the paper's thresholds.
  const ExtractOptions defaults;
  EXPECT_EQ(defaults.filter.max_length_variation, 15.0);
  EXPECT_EQ(defaults.hypotheses.min_rotation, 0.4);
  EXPECT_EQ(defaults.verify.max_inaccuracy, 20.0);
  EXPECT_EQ(defaults.hypotheses.num_windows, 20);
}

// Degenerate inputs: an error with a message, never a crash or a model.
void expect_error(const Trajectories& tracks, const std::string& needle) {
  try {
    extract(tracks, ExtractOptions{});
    FAIL() << "expected an error containing '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::vector<std::vector<Eigen::Vector2d>> moving(const std::vector<Eigen::Vector2d>& frame0,
                                                 int frames) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (int t = 0; t < frames; ++t) {
    out.push_back(frame0);
    for (auto& p : out.back()) p += Eigen::Vector2d(t, 0.5 * t);
  }
  return out;
}

TEST(ExtractDegenerate, FewerThanThreePoints) {
  expect_error(Trajectories::from_frames(moving({{0, 0}, {10, 0}}, 5)), "at least 3 points");
}

TEST(ExtractDegenerate, OneFrame) {
  expect_error(Trajectories::from_frames(moving({{0, 0}, {10, 0}, {0, 10}}, 1)),
               "at least 2 frames");
}

TEST(ExtractDegenerate, CollinearPoints) {
  expect_error(Trajectories::from_frames(moving({{0, 0}, {10, 10}, {20, 20}, {35, 35}}, 5)),
               "collinear");
}

TEST(ExtractDegenerate, DuplicatePointsInFrameZero) {
  expect_error(Trajectories::from_frames(moving({{0, 0}, {10, 0}, {0, 10}, {10, 0}}, 5)),
               "points 1 and 3 are both at (10, 0) in frame 0");
}

TEST(ExtractDegenerate, NanAndInfiniteCoordinates) {
  auto frames = moving({{0, 0}, {10, 0}, {0, 10}}, 5);
  frames[3][2].x() = std::numeric_limits<double>::quiet_NaN();
  expect_error(Trajectories::from_frames(frames), "point 2 at frame 3 has a non-finite position");
  frames[3][2].x() = 0;
  frames[1][0].y() = std::numeric_limits<double>::infinity();
  expect_error(Trajectories::from_frames(frames), "point 0 at frame 1 has a non-finite position");
}

}  // namespace
}  // namespace armature
