// Stage 4: the irregular graph pyramid, inspected level by level.
#include "armature/pyramid.h"

#include "armature/synth/analytic.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <functional>
#include <numeric>
#include <set>

namespace armature {
namespace {

// A strip of n base vertices (0–1–2–…), vertex v with signal value(v) · ramp.
PyramidInput strip(int n, const std::function<double(int)>& value, int frames = 30) {
  PyramidInput in;
  in.signals.resize(frames, n);
  for (int v = 0; v < n; ++v) {
    in.triangle_ids.push_back(100 + v);
    for (int t = 0; t < frames; ++t) in.signals(t, v) = value(v) * t / (frames - 1.0);
    if (v > 0) in.adjacency.push_back({v - 1, v});
  }
  in.dissimilarity = reference::base_dissimilarities(in.signals, in.adjacency);
  return in;
}

// Invariants every pyramid keeps, checked on each level.
void expect_consistent(const Pyramid& pyramid, const PyramidInput& in, const MergeRule& rule) {
  ASSERT_FALSE(pyramid.levels.empty());
  for (size_t k = 0; k < pyramid.levels.size(); ++k) {
    const PyramidLevel& level = pyramid.levels[k];
    // Every base triangle lies in exactly one receptive field.
    std::vector<int> seen;
    ASSERT_EQ(level.signals.cols(), static_cast<Eigen::Index>(level.vertices.size()));
    for (size_t index = 0; index < level.vertices.size(); ++index) {
      const PyramidVertex& v = level.vertices[index];
      EXPECT_TRUE(std::is_sorted(v.receptive_field.begin(), v.receptive_field.end()));
      seen.insert(seen.end(), v.receptive_field.begin(), v.receptive_field.end());
      // The carried signal is the mean of the base signals of the receptive field.
      Eigen::VectorXd mean = Eigen::VectorXd::Zero(in.signals.rows());
      for (int r : v.receptive_field) {
        const auto base = std::find(in.triangle_ids.begin(), in.triangle_ids.end(), r);
        mean += in.signals.col(base - in.triangle_ids.begin());
      }
      mean /= v.size();
      EXPECT_LT((level.signal(index) - mean).cwiseAbs().maxCoeff(), 1e-12) << "level " << k;
    }
    std::sort(seen.begin(), seen.end());
    EXPECT_EQ(seen, std::vector<int>(in.triangle_ids.begin(), in.triangle_ids.end())) << "level " << k;
    for (const auto& e : level.edges) EXPECT_LT(e.u, e.v);

    if (k + 1 == pyramid.levels.size()) {
      // Top: nothing more contracts — each vertex's lightest edge fails the test.
      EXPECT_TRUE(level.parent.empty());
      EXPECT_TRUE(level.kernel_edges.empty());
      for (size_t v = 0; v < level.vertices.size(); ++v) {
        int lightest = -1;
        for (size_t e = 0; e < level.edges.size(); ++e) {
          const auto& edge = level.edges[e];
          if (edge.u != static_cast<int>(v) && edge.v != static_cast<int>(v)) continue;
          if (lightest < 0 || edge.weight < level.edges[lightest].weight) lightest = e;
        }
        if (lightest < 0) continue;
        const auto& edge = level.edges[lightest];
        EXPECT_FALSE(rule.contract(level, edge.u, edge.v, edge.weight));
      }
      continue;
    }
    const PyramidLevel& up = pyramid.levels[k + 1];
    ASSERT_EQ(level.parent.size(), level.vertices.size());
    // One survivor per kernel; the next level has one vertex per survivor.
    const int survivors = std::count(level.survivor.begin(), level.survivor.end(), true);
    EXPECT_EQ(survivors, static_cast<int>(up.vertices.size()));
    EXPECT_LT(up.vertices.size(), level.vertices.size()) << "a level must contract something";
    // A parent's receptive field is the union of its children's, and Int never decreases.
    std::vector<std::vector<int>> union_of(up.vertices.size());
    for (size_t v = 0; v < level.vertices.size(); ++v) {
      const int p = level.parent[v];
      union_of[p].insert(union_of[p].end(), level.vertices[v].receptive_field.begin(),
                         level.vertices[v].receptive_field.end());
      EXPECT_GE(up.vertices[p].internal, level.vertices[v].internal);
      if (level.survivor[v]) {
        for (size_t w = 0; w < v; ++w) EXPECT_NE(level.parent[w], p) << "survivor is lowest";
      }
    }
    for (size_t p = 0; p < up.vertices.size(); ++p) {
      std::sort(union_of[p].begin(), union_of[p].end());
      EXPECT_EQ(union_of[p], up.vertices[p].receptive_field);
    }
    // Kernel edges join vertices that now share a parent, and form a forest.
    const int kernels = static_cast<int>(level.vertices.size()) - survivors;
    EXPECT_EQ(static_cast<int>(level.kernel_edges.size()), kernels);
    for (int e : level.kernel_edges) {
      EXPECT_EQ(level.parent[level.edges[e].u], level.parent[level.edges[e].v]);
    }
    // No self-loops, no parallel edges.
    std::set<std::pair<int, int>> pairs;
    for (const auto& e : up.edges) {
      EXPECT_NE(e.u, e.v);
      EXPECT_TRUE(pairs.insert({e.u, e.v}).second);
    }
  }
}

TEST(Pyramid, EqualSignalsMergeIntoOneVertexAtTheTop) {
  const PyramidInput in = strip(40, [](int) { return 0.7; });
  PyramidOptions options;
  const Pyramid pyramid = build_pyramid(in, options);
  ASSERT_EQ(pyramid.top().vertices.size(), 1u);
  EXPECT_EQ(pyramid.top().vertices[0].size(), 40);
  expect_consistent(pyramid, in, *make_merge_rule(options));
}

TEST(Pyramid, TwoGroupsWithDifferentSignalsStayApart) {
  for (MergeCriterion criterion : {MergeCriterion::kMstContrast, MergeCriterion::kPartSignal}) {
    SCOPED_TRACE(to_string(criterion));
    const PyramidInput in = strip(30, [](int v) { return v < 18 ? 0.0 : 1.2; });
    PyramidOptions options;
    options.criterion = criterion;
    const Pyramid pyramid = build_pyramid(in, options);
    ASSERT_EQ(pyramid.top().vertices.size(), 2u);
    std::vector<int> first(18), second(12);
    std::iota(first.begin(), first.end(), 100);
    std::iota(second.begin(), second.end(), 118);
    EXPECT_EQ(pyramid.top().vertices[0].receptive_field, first);
    EXPECT_EQ(pyramid.top().vertices[1].receptive_field, second);
    EXPECT_NEAR(pyramid.top().edges.at(0).weight, 1.2, 1e-12);
    expect_consistent(pyramid, in, *make_merge_rule(options));
  }
}

TEST(Pyramid, TheThresholdBaselineGivesTheComponentsOfEdgesAtMostTheThreshold) {
  // Signals 0, 0.1, 0.2, …: neighbours differ by 0.1 except at v = 10 (by 0.5) and v = 20 (by
  // 0.3). With threshold 0.35 the strip cuts only at v = 10; with 0.2, at 10 and 20; a chain of
  // small steps is one part however far its ends drift apart, as a global threshold makes it.
  const PyramidInput in = strip(30, [](int v) { return 0.1 * v + (v >= 10 ? 0.4 : 0) + (v >= 20 ? 0.2 : 0); });
  for (const auto& [threshold, cuts] : std::vector<std::pair<double, std::vector<int>>>{{0.35, {10}}, {0.2, {10, 20}}}) {
    PyramidOptions options;
    options.criterion = MergeCriterion::kThreshold;
    options.threshold = threshold;
    const Pyramid pyramid = build_pyramid(in, options);
    ASSERT_EQ(pyramid.top().vertices.size(), cuts.size() + 1) << threshold;
    for (size_t k = 0; k <= cuts.size(); ++k) {
      const int from = k == 0 ? 0 : cuts[k - 1], to = k == cuts.size() ? 30 : cuts[k];
      std::vector<int> field(to - from);
      std::iota(field.begin(), field.end(), 100 + from);
      EXPECT_EQ(pyramid.top().vertices[k].receptive_field, field) << threshold << " part " << k;
    }
    expect_consistent(pyramid, in, *make_merge_rule(options));
  }
}

TEST(Pyramid, ContrastTestUsesIntAndAlphaOverSize) {
  // Noise inside each group (weights up to 0.1) merges; a 0.5 step between groups does not once
  // the groups are larger than α / (0.5 − 0.1) triangles.
  const PyramidInput in = strip(60, [](int v) { return (v < 30 ? 0.0 : 0.5) + 0.05 * (v % 3); });
  PyramidOptions options;
  options.criterion = MergeCriterion::kMstContrast;
  options.alpha = 1.0;
  const Pyramid pyramid = build_pyramid(in, options);
  ASSERT_EQ(pyramid.top().vertices.size(), 2u);
  EXPECT_EQ(pyramid.top().vertices[0].size(), 30);
  EXPECT_NEAR(pyramid.top().vertices[0].internal, 0.1, 1e-12);
  // A large α lets the step through.
  options.alpha = 1000;
  EXPECT_EQ(build_pyramid(in, options).top().vertices.size(), 1u);
}

TEST(Pyramid, BaseLevelIsTheDualGraphOfRelevantTriangles) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(2));
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  const FilterResult filter = filter_triangles(scene.tracks, tri, {});
  const PyramidInput in = reference::base_of(scene.tracks, tri, filter);
  const int relevant = std::count(filter.relevant.begin(), filter.relevant.end(), true);
  ASSERT_EQ(static_cast<int>(in.triangle_ids.size()), relevant);
  for (const auto& [u, v] : in.adjacency) {
    const auto& a = tri.triangles[in.triangle_ids[u]];
    const auto& b = tri.triangles[in.triangle_ids[v]];
    int shared = 0;
    for (int i : a) shared += std::count(b.begin(), b.end(), i);
    EXPECT_EQ(shared, 2) << "dual edges join triangles sharing an edge";
  }
  const Pyramid pyramid = build_pyramid(in, PyramidOptions{});
  EXPECT_EQ(pyramid.top().vertices.size(), 2u);
  expect_consistent(pyramid, in, *make_merge_rule(PyramidOptions{}));
}

// G_0's Δ as stage 3 hands it over (computed with the signals) builds the same pyramid as Δ
// taken from the finished signals, with either criterion.
TEST(Pyramid, GivenBaseDissimilaritiesBuildTheSamePyramid) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(3, 301, 0.7));
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  const FilterResult filter = filter_triangles(scene.tracks, tri, {});
  const PyramidInput given = reference::base_of(scene.tracks, tri, filter, 2);
  ASSERT_EQ(given.dissimilarity.size(), given.adjacency.size());
  PyramidInput computed = given;
  computed.dissimilarity = reference::base_dissimilarities(computed.signals, computed.adjacency);
  for (MergeCriterion criterion : {MergeCriterion::kPartSignal, MergeCriterion::kMstContrast}) {
    PyramidOptions options;
    options.criterion = criterion;
    const Pyramid a = build_pyramid(given, options), b = build_pyramid(computed, options);
    ASSERT_EQ(a.levels.size(), b.levels.size());
    for (size_t k = 0; k < a.levels.size(); ++k) {
      ASSERT_EQ(a.levels[k].edges.size(), b.levels[k].edges.size());
      for (size_t e = 0; e < a.levels[k].edges.size(); ++e) {
        EXPECT_EQ(a.levels[k].edges[e].weight, b.levels[k].edges[e].weight) << "level " << k;
      }
      EXPECT_EQ(a.levels[k].parent, b.levels[k].parent) << "level " << k;
      // The part-signal weight is the dissimilarity of the carried signals, also where it is
      // taken from the base (two single triangles).
      for (const PyramidEdge& e : a.levels[k].edges) {
        if (criterion != MergeCriterion::kPartSignal) break;
        ASSERT_EQ(e.weight, dissimilarity(a.levels[k].signal(e.u), a.levels[k].signal(e.v)))
            << "level " << k;
      }
    }
    EXPECT_GT(a.levels.size(), 2u);
  }
  PyramidInput short_of_one = given;
  short_of_one.dissimilarity.pop_back();
  EXPECT_THROW(build_pyramid(short_of_one, PyramidOptions{}), Error);
}

// Carried up in place (keep_level_signals false, as extract builds it), the pyramid is the one
// that keeps every level's signals, bit for bit, at any thread count: each level's parents,
// edge weights and Int, and the top's signals, which are the only ones it keeps.
TEST(Pyramid, SignalsCarriedUpInPlaceAreTheKeptOnes) {
  const synth::Scene scene = synth::make_chain(synth::chain_options(4, 201, 0.7));
  const Triangulation tri = triangulate(first_frame(scene.tracks));
  const FilterResult filter = filter_triangles(scene.tracks, tri, {});
  const PyramidInput in = reference::base_of(scene.tracks, tri, filter, 2);
  const Pyramid kept = build_pyramid(in, PyramidOptions{}, 2, true);
  ASSERT_GT(kept.levels.size(), 3u);
  for (int threads : {1, 2}) {
    const Pyramid carried = build_pyramid(in, PyramidOptions{}, threads, false);
    ASSERT_EQ(carried.levels.size(), kept.levels.size());
    for (size_t k = 0; k < kept.levels.size(); ++k) {
      const PyramidLevel &a = kept.levels[k], &b = carried.levels[k];
      EXPECT_EQ(a.parent, b.parent) << "level " << k;
      ASSERT_EQ(a.edges.size(), b.edges.size()) << "level " << k;
      for (size_t e = 0; e < a.edges.size(); ++e) EXPECT_EQ(a.edges[e].weight, b.edges[e].weight) << "level " << k;
      ASSERT_EQ(a.vertices.size(), b.vertices.size()) << "level " << k;
      for (size_t v = 0; v < a.vertices.size(); ++v) EXPECT_EQ(a.vertices[v].internal, b.vertices[v].internal);
      EXPECT_EQ(b.signals.size(), k + 1 == kept.levels.size() ? a.signals.size() : 0) << "level " << k;
    }
    EXPECT_TRUE(carried.top().signals == kept.top().signals) << threads << " threads";
  }
}

TEST(Pyramid, MergeRuleIsPluggable) {
  struct NeverContract : MergeRule {
    double weight(const PyramidLevel&, int, int, double w) const override { return w; }
    bool contract(const PyramidLevel&, int, int, double) const override { return false; }
  };
  const PyramidInput in = strip(10, [](int) { return 0.0; });
  const Pyramid pyramid = build_pyramid(in, NeverContract{});
  EXPECT_EQ(pyramid.levels.size(), 1u);
  EXPECT_EQ(pyramid.top().vertices.size(), 10u);
}

TEST(Pyramid, RejectsAdjacencyOutsideTheBase) {
  PyramidInput in = strip(3, [](int) { return 0.0; });
  in.adjacency.push_back({1, 7});
  EXPECT_THROW(build_pyramid(in, PyramidOptions{}), Error);
}

TEST(Pyramid, OptionsValidateAndCriterionNamesRoundTrip) {
  PyramidOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.alpha = -1;
  EXPECT_NE(o.validate().find("alpha: must be in (0, inf), got -1"), std::string::npos);
  for (MergeCriterion c : {MergeCriterion::kMstContrast, MergeCriterion::kPartSignal}) {
    PyramidOptions p;
    apply_setting(pyramid_settings(), "criterion", Json(to_string(c)), "test", &p);
    EXPECT_EQ(p.criterion, c);
  }
  EXPECT_THROW(apply_setting(pyramid_settings(), "criterion", Json("median"), "test", &o), Error);
}

}  // namespace
}  // namespace armature
