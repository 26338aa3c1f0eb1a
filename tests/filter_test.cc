// Stage 2: edge length variation, relevant and separating triangles, objects.
#include "armature/filter.h"

#include "armature/synth/analytic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace armature {
namespace {

TEST(Filter, LengthVariationIsMaxMinusMinLength) {
  // Point 2 moves away from the rigid pair 0–1 and comes back.
  std::vector<std::vector<Eigen::Vector2d>> p;
  for (double y : {30.0, 45.0, 38.0, 20.0}) p.push_back({{0, 0}, {40, 0}, {0, y}});
  const Trajectories tracks = Trajectories::from_frames(p);
  const Triangulation tri = triangulate(first_frame(tracks));
  ASSERT_EQ(tri.num_triangles(), 1);
  FilterOptions options;
  options.max_length_variation = 15;
  options.adaptive = false;
  const FilterResult f = filter_triangles(tracks, tri, options);
  // edges sorted: (0,1), (0,2), (1,2)
  EXPECT_NEAR(f.length_variation[0], 0, 1e-12);
  EXPECT_NEAR(f.length_variation[1], 25, 1e-12);
  EXPECT_NEAR(f.length_variation[2], std::hypot(40, 45) - std::hypot(40, 20), 1e-12);
  EXPECT_FALSE(f.relevant[0]);
  EXPECT_EQ(f.num_objects, 0);
  EXPECT_EQ(f.object[0], -1);

  options.max_length_variation = 25.0001;
  EXPECT_TRUE(filter_triangles(tracks, tri, options).relevant[0]);
  options.max_length_variation = 25;  // strictly below ε_r
  EXPECT_FALSE(filter_triangles(tracks, tri, options).relevant[0]);
}

TEST(Filter, TrianglesWithinALinkAreRelevantAndAcrossAHingeSeparating) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(3));
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  const FilterResult f = filter_triangles(scene.tracks, tri, {});
  int within = 0, across = 0;
  for (int r = 0; r < tri.num_triangles(); ++r) {
    std::set<int> links;
    for (int i : tri.triangles[r]) links.insert(scene.part_of_point[i]);
    if (links.size() == 1) {
      ++within;
      EXPECT_TRUE(f.relevant[r]) << "triangle " << r;
    } else {
      ++across;
      EXPECT_FALSE(f.relevant[r]) << "triangle " << r;
    }
  }
  EXPECT_GT(within, 0);
  EXPECT_GT(across, 0);
}

TEST(Filter, ObjectsAreComponentsOfRelevantTriangles) {
  const synth::Scene scene = synth::make_spinner_and_slider(60);
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  const FilterResult f = filter_triangles(scene.tracks, tri, {});
  ASSERT_EQ(f.num_objects, 2);
  std::set<int> objects_of_body[2];
  for (int r = 0; r < tri.num_triangles(); ++r) {
    if (!f.relevant[r]) continue;
    objects_of_body[scene.part_of_point[tri.triangles[r][0]]].insert(f.object[r]);
  }
  EXPECT_EQ(objects_of_body[0].size(), 1u);
  EXPECT_EQ(objects_of_body[1].size(), 1u);
  EXPECT_NE(*objects_of_body[0].begin(), *objects_of_body[1].begin());
  // Object ids follow the lowest triangle of each object.
  int first_relevant = 0;
  while (!f.relevant[first_relevant]) ++first_relevant;
  EXPECT_EQ(f.object[first_relevant], 0);
}

// The adaptive threshold estimates the per-frame length noise s = σ√2 of σ px tracker noise and
// keeps ε_r where the noise is small.
TEST(Filter, AdaptiveThresholdFollowsTheTrackerNoise) {
  for (double sigma : {0.5, 2.0, 4.0}) {
    const synth::Scene scene = synth::make_chain(synth::chain_options(3, 300, sigma));
    const Triangulation tri = triangulate(first_frame(scene.tracks));
    const FilterResult f = filter_triangles(scene.tracks, tri, {});
    EXPECT_NEAR(f.length_noise, sigma * std::sqrt(2.0), 0.1 * sigma) << sigma;
    const double range = 2 * std::sqrt(2 * std::log(300.0));
    EXPECT_DOUBLE_EQ(f.threshold, std::max(15.0, 1.25 * f.length_noise * range));
    FilterOptions fixed;
    fixed.adaptive = false;
    EXPECT_EQ(filter_triangles(scene.tracks, tri, fixed).threshold, 15.0);
  }
}

// At σ = 2 px a fixed ε_r = 15 px makes every rigid triangle separating; the adaptive one keeps
// them relevant.
TEST(Filter, AdaptiveThresholdKeepsNoisyLinksRelevant) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(3, 300, 2));
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  FilterOptions fixed;
  fixed.adaptive = false;
  const FilterResult paper = filter_triangles(scene.tracks, tri, fixed);
  const FilterResult adaptive = filter_triangles(scene.tracks, tri, {});
  const auto count = [](const std::vector<bool>& v) { return std::count(v.begin(), v.end(), true); };
  EXPECT_LT(count(paper.relevant), tri.num_triangles() / 4);
  EXPECT_GT(count(adaptive.relevant), tri.num_triangles() / 2);
}

TEST(Filter, ValidateNamesTheField) {
  FilterOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.max_length_variation = 0;
  EXPECT_NE(o.validate().find("eps_r"), std::string::npos);
  o.max_length_variation = std::nan("");
  EXPECT_FALSE(o.validate().empty());
}

}  // namespace
}  // namespace armature
