// The demo's committed trajectories (tests/data/three_link_chain.csv): regenerated from the
// analytic scene byte for byte, and extracted to the chain they show. Set
// ARMATURE_UPDATE_GOLDEN=1 to rewrite the file after a deliberate change of the scene.
#include "armature/extract.h"
#include "armature/json.h"
#include "armature/trajectories_io.h"

#include "armature/synth/analytic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <set>

namespace armature {
namespace {

const std::string kDemoCsv = std::string(ARMATURE_SOURCE_DIR) + "/tests/data/three_link_chain.csv";

synth::Scene demo_scene() {
  synth::ChainSceneOptions o;
  o.links = 3;
  o.frames = 100;
  o.sigma = 0.5;
  o.seed = 2011;
  synth::Scene scene = synth::make_chain(o);
  for (auto& p : scene.tracks.p_image) {  // millipixels are plenty and keep the file small
    p = (p * 1000).array().round() / 1000;
  }
  return scene;
}

TEST(DemoData, MatchesItsGenerator) {
  const std::string csv = trajectories_to_csv(demo_scene().tracks);
  if (std::getenv("ARMATURE_UPDATE_GOLDEN")) write_text_file_atomic(kDemoCsv, csv);
  EXPECT_EQ(read_text_file(kDemoCsv), csv) << "regenerate with ARMATURE_UPDATE_GOLDEN=1";
}

TEST(DemoData, ExtractsTheThreeLinkChain) {
  const synth::Scene scene = demo_scene();
  const Model model = extract(read_trajectories_csv(kDemoCsv), ExtractOptions::paper());
  ASSERT_EQ(model.parts.size(), 3u);
  ASSERT_EQ(model.joints.size(), 2u);
  std::vector<int> link_of_part;
  for (const ModelPart& part : model.parts) {
    std::set<int> links;
    for (int id : part.points) links.insert(scene.part_of_point[id]);
    ASSERT_EQ(links.size(), 1u);
    link_of_part.push_back(*links.begin());
  }
  for (const ModelJoint& joint : model.joints) {
    const int a = link_of_part[joint.parts[0]], b = link_of_part[joint.parts[1]];
    ASSERT_EQ(std::abs(a - b), 1);
    const auto& truth = scene.joint_tracks[std::min(a, b)];
    double mean = 0;
    for (size_t t = 0; t < truth.size(); ++t) mean += (joint.track[t] - truth[t]).norm() / truth.size();
    EXPECT_LT(mean, 2.0) << "joint " << a << "-" << b;
  }
}

}  // namespace
}  // namespace armature
