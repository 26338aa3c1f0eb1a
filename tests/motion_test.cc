// Stage 5b: merging parts by rigid motion, the noise scale, and assignment by motion.
#include "armature/motion.h"

#include "armature/synth/analytic.h"
#include "armature/synth/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace armature {
namespace {

// Parts given as point sets over a chain's points: each part gets every triangle whose three
// vertices it holds, and its centroid and orientation signal from its points (the test checks
// the labels, not the frames).
PartsResult given_parts(const Trajectories& tracks, const Triangulation& tri, const std::vector<int>& label) {
  PartsResult r;
  int num = 0;
  for (int l : label) num = std::max(num, l + 1);
  r.parts.resize(num);
  r.part_of_point = label;
  for (int i = 0; i < static_cast<int>(label.size()); ++i) {
    if (label[i] >= 0) r.parts[label[i]].points.push_back(i);
    else r.unassigned.push_back(i);
  }
  for (size_t k = 0; k < tri.triangles.size(); ++k) {
    const auto& t = tri.triangles[k];
    if (label[t[0]] >= 0 && label[t[0]] == label[t[1]] && label[t[1]] == label[t[2]]) {
      r.parts[label[t[0]]].triangles.push_back(static_cast<int>(k));
    }
  }
  for (Part& p : r.parts) {
    p.object = 0;
    p.frame_points = p.points;
    p.centroid = mean_track(tracks, p.points);
    p.orientation = Eigen::VectorXd::Zero(tracks.num_frames);
  }
  return r;
}

struct Case {
  synth::Scene scene;
  Triangulation tri;
  FilterResult filter;
};

Case chain_case(const synth::ChainSceneOptions& o) {
  Case c{synth::make_chain(o), {}, {}};
  c.tri = triangulate(first_frame(c.scene.tracks));
  c.filter = filter_triangles(c.scene.tracks, c.tri, FilterOptions{});
  return c;
}
Case chain_case(int links, double sigma) { return chain_case(synth::chain_options(links, 100, sigma)); }

// Labels of a result's points, by true link: for each true link, the set of found labels.
std::map<int, std::set<int>> found_labels(const Case& c, const PartsResult& r) {
  std::map<int, std::set<int>> out;
  for (size_t i = 0; i < r.part_of_point.size(); ++i) out[c.scene.part_of_point[i]].insert(r.part_of_point[i]);
  return out;
}

TEST(Motion, FragmentsOfOneLinkMergeAndLinksAcrossAHingeDoNot) {
  const Case c = chain_case(3, 0.5);
  // Each link cut in two along its length: six parts for three bodies.
  std::vector<int> label(c.scene.part_of_point.size());
  for (size_t i = 0; i < label.size(); ++i) {
    const int link = c.scene.part_of_point[i];
    const Eigen::Vector2d local = Eigen::Rotation2Dd(-c.scene.angle[link][0]) *
                                  (c.scene.tracks.at(0, static_cast<int>(i)) - c.scene.hinge[link][0]);
    label[i] = 2 * link + (local.x() > 80 ? 1 : 0);
  }
  PartsResult r = given_parts(c.scene.tracks, c.tri, label);
  const MotionResult m = group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &r);
  EXPECT_EQ(m.merges, 3);
  ASSERT_EQ(r.parts.size(), 3u);
  for (const auto& [link, labels] : found_labels(c, r)) {
    ASSERT_EQ(labels.size(), 1u) << "link " << link;
    EXPECT_EQ(*labels.begin(), link);  // ids in the order of the lowest former id
  }
  EXPECT_TRUE(r.unassigned.empty());
}

TEST(Motion, NoiseScaleIsTheResidualOfIndependentTrackerNoise) {
  // One rigid link with noise σ per coordinate in every frame, frame 0's too: a point's residual
  // under the exact motion is the distance between two independent 2D Gaussian errors, RMS 2σ.
  // So is w (step 1b), from the third differences of the edges as the link turns: the motion
  // drops out of them, the white noise stays.
  for (double sigma : {0.25, 1.0, 3.0}) {
    const Case c = chain_case(1, sigma);
    PartsResult r = given_parts(c.scene.tracks, c.tri, c.scene.part_of_point);
    const MotionResult m = group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &r);
    EXPECT_NEAR(m.noise, 2 * sigma, 0.1 * 2 * sigma) << sigma;
    EXPECT_NEAR(m.white, 2 * sigma, 0.03 * 2 * sigma) << sigma;
  }
}

TEST(Motion, WhiteNoiseOfAFastTurningLinkIsNotItsTurn) {
  // One rigid link spinning at 0.6 rad a frame: the third differences of its edges' vectors keep
  // the turn, |edge| (2 sin 0.3)³ ≈ 2.5 px a frame on its 12 px edges, beside white noise's
  // √40 σ (w from them alone: 1.22 px at σ 0.5, 2.15 at σ 1: checked); their lengths do not.
  for (double sigma : {0.5, 1.0}) {
    synth::ChainSceneOptions o = synth::chain_options(1, 100, sigma);
    o.root_turn = 0.6 * (o.frames - 1);
    const Case c = chain_case(o);
    PartsResult r = given_parts(c.scene.tracks, c.tri, c.scene.part_of_point);
    const MotionResult m = group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &r);
    EXPECT_NEAR(m.white, 2 * sigma, 0.03 * 2 * sigma) << sigma;
    EXPECT_NEAR(m.noise, 2 * sigma, 0.1 * 2 * sigma) << sigma;
  }
}

TEST(Motion, NoiseScaleOfAPartAcrossAHingeIsItsMainLinksNoise) {
  // One part over a link and a third of the next one's points (the rest in no part): its
  // least-squares fit follows neither, and the median residual under it measures the hinge's
  // turn. The trimmed fit follows the link with most of the part's points.
  const Case c = chain_case(2, 0.5);
  std::vector<int> label(c.scene.part_of_point.size(), 0);
  int seen = 0;
  for (size_t i = 0; i < label.size(); ++i) {
    if (c.scene.part_of_point[i] == 1 && seen++ % 3 != 0) label[i] = -1;
  }
  PartsResult r = given_parts(c.scene.tracks, c.tri, label);
  const MotionResult m = group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &r);
  EXPECT_NEAR(m.noise, 2 * 0.5, 0.15 * 2 * 0.5);
}

TEST(Motion, AFragmentThatIsAnObjectOfItsOwnDoesNotSetTheNoiseScale) {
  // Two links, each its part, and a fragment of one triangle that the filter left as a second
  // object, with two of its points (the third went to a link), one on each link: its fit
  // measures the change of their distance as the hinge turns. With one vote per object the
  // larger of the two medians was the fragment's; a part of fewer than min_triangles triangles,
  // which the stage drops, does not speak for its object.
  const Case c = chain_case(2, 0.5);
  std::vector<int> label = c.scene.part_of_point;
  const auto& link = c.scene.part_of_point;
  for (int want : {0, 1}) {
    int far = -1;  // the point of link `want`, not yet taken, farthest from the hinge
    double distance = -1;
    for (int i = 0; i < static_cast<int>(link.size()); ++i) {
      const double d = (c.scene.tracks.at(0, i) - c.scene.hinge[1][0]).norm();
      if (link[i] == want && label[i] != 2 && d > distance) distance = d, far = i;
    }
    label[far] = 2;
  }
  FilterResult filter = c.filter;
  filter.num_objects = 2;
  auto noise_with = [&](int min_triangles) {
    PartsResult r = given_parts(c.scene.tracks, c.tri, label);
    r.parts[2].object = 1;
    r.parts[2].triangles = {0};  // one triangle, whichever: only the count matters here
    return group_by_motion(c.scene.tracks, c.tri, filter, MotionOptions{}, min_triangles, &r).noise;
  };
  const double kept = noise_with(4), every = noise_with(1);
  EXPECT_NEAR(kept, 2 * 0.5, 0.15 * 2 * 0.5);
  EXPECT_GT(every, 3 * kept);  // what the fragment's vote did, so that the case tests it
}

TEST(Motion, PointsGoToThePartWhoseMotionFitsThemAndOutliersToNone) {
  Case c = chain_case(2, 0.5);
  std::vector<int> label = c.scene.part_of_point;
  // Five points of link 1 labelled as link 0, five points in no part, and one point that
  // wanders (a tracker that slipped) labelled as link 0.
  std::vector<int> wrong, loose;
  for (size_t i = 0; i < label.size() && (wrong.size() < 5 || loose.size() < 5); ++i) {
    if (label[i] == 1 && wrong.size() < 5 && i % 3 == 0) {
      label[i] = 0;
      wrong.push_back(static_cast<int>(i));
    } else if (label[i] == 0 && loose.size() < 5 && i % 3 == 1) {
      label[i] = -1;
      loose.push_back(static_cast<int>(i));
    }
  }
  int slipped = -1;
  for (size_t i = 0; i < label.size(); ++i) {
    if (label[i] == 0 && i % 3 == 2) {
      slipped = static_cast<int>(i);
      break;
    }
  }
  ASSERT_GE(slipped, 0);
  synth::Random random(5, 0);
  Eigen::Vector2d walk = c.scene.tracks.at(0, slipped);
  for (int t = 1; t < c.scene.tracks.num_frames; ++t) {
    walk += Eigen::Vector2d(3 * random.normal(), 3 * random.normal());
    c.scene.tracks.at(t, slipped) = walk;
  }
  PartsResult r = given_parts(c.scene.tracks, c.tri, label);
  group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &r);
  ASSERT_EQ(r.parts.size(), 2u);
  for (int i : wrong) EXPECT_EQ(r.part_of_point[i], 1) << i;
  for (int i : loose) EXPECT_EQ(r.part_of_point[i], 0) << i;
  EXPECT_EQ(r.part_of_point[slipped], -1);
  EXPECT_EQ(r.unassigned, std::vector<int>{slipped});
  for (size_t i = 0; i < label.size(); ++i) {
    if (static_cast<int>(i) != slipped) {
      EXPECT_EQ(r.part_of_point[i], c.scene.part_of_point[i]) << i;
    }
  }
}

TEST(Motion, PointsInNoPartThatMoveAsOneBecomeAPartOfTheirOwn) {
  // Link 1's points in no part (as when all of its triangles reach across to another body): the
  // rigid edges among them make a seed, which takes them all, and its frame is their rigid fit
  // (exact data: exactly the link's turn).
  const Case c = chain_case(2, 0);
  std::vector<int> label = c.scene.part_of_point;
  for (int& l : label) {
    if (l == 1) l = -1;
  }
  PartsResult r = given_parts(c.scene.tracks, c.tri, label);
  ASSERT_EQ(r.parts.size(), 1u);
  group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 4, &r);
  ASSERT_EQ(r.parts.size(), 2u);
  EXPECT_TRUE(r.parts[1].triangles.empty());
  EXPECT_EQ(r.part_of_point, c.scene.part_of_point);
  const Part& seed = r.parts[1];
  for (int t = 0; t < c.scene.tracks.num_frames; ++t) {
    EXPECT_NEAR(seed.orientation[t], c.scene.angle[1][t] - c.scene.angle[1][0], 1e-9) << t;
  }
  // Without rigid frames there are no seeds: those points stay out.
  MotionOptions no_frames;
  no_frames.rigid_frames = false;
  PartsResult without = given_parts(c.scene.tracks, c.tri, label);
  group_by_motion(c.scene.tracks, c.tri, c.filter, no_frames, 4, &without);
  EXPECT_EQ(without.parts.size(), 1u);
}

TEST(Motion, TwoPointsOfASparselyTrackedLinkBecomeItsPart) {
  // A chain whose second link is tracked at two neighbouring points only, both in no part: two
  // points fix a rigid motion, so they are a seed, which keeps them.
  const Case full = chain_case(2, 0.5);
  const Trajectories& all = full.scene.tracks;
  std::vector<int> keep, truth;
  int far = -1;
  for (int i = 0; i < all.num_points(); ++i) {
    if (full.scene.part_of_point[i] == 0) {
      keep.push_back(i);
    } else if (far < 0 || all.at(0, i).x() > all.at(0, far).x()) {
      far = i;
    }
  }
  int near = -1;
  for (int i = 0; i < all.num_points(); ++i) {
    if (full.scene.part_of_point[i] == 1 && i != far &&
        (near < 0 || (all.at(0, i) - all.at(0, far)).norm() < (all.at(0, near) - all.at(0, far)).norm())) {
      near = i;
    }
  }
  keep.push_back(far);
  keep.push_back(near);
  std::vector<std::vector<Eigen::Vector2d>> frames(all.num_frames);
  for (int t = 0; t < all.num_frames; ++t) {
    for (int i : keep) frames[t].push_back(all.at(t, i));
  }
  const Trajectories tracks = Trajectories::from_frames(frames);
  const Triangulation tri = triangulate(first_frame(tracks));
  const FilterResult filter = filter_triangles(tracks, tri, FilterOptions{});
  const int n = tracks.num_points();
  std::vector<int> label(n, 0);
  label[n - 2] = label[n - 1] = -1;
  PartsResult r = given_parts(tracks, tri, label);
  group_by_motion(tracks, tri, filter, MotionOptions{}, 4, &r);
  ASSERT_EQ(r.parts.size(), 2u);
  EXPECT_EQ(r.parts[1].points, (std::vector<int>{n - 2, n - 1}));
  EXPECT_EQ(r.parts[0].points.size(), static_cast<size_t>(n - 2));
  EXPECT_TRUE(r.unassigned.empty());
}

TEST(Motion, TwoPiecesOfALinkThatAnotherBodyCrossesMerge) {
  // A bar whose middle another body covers in the image: its two ends share no triangulation
  // edge, only a neighbour (the crossing body, which turns the other way), and are one part.
  const int frames = 60;
  synth::Random random(7, 0);
  std::vector<Eigen::Vector2d> bar, cross;
  for (int x = 0; x <= 200; x += 10) {
    for (int y = 0; y <= 20; y += 10) {
      if (x < 80 || x > 120) bar.push_back({x + random.uniform(-2, 2), y + random.uniform(-2, 2)});
    }
  }
  for (int x = 85; x <= 115; x += 10) {
    for (int y = -40; y <= 60; y += 10) cross.push_back({x + random.uniform(-2, 2), y + random.uniform(-2, 2)});
  }
  const Eigen::Vector2d pivot(100, 10);
  auto jitter = [&random] { return Eigen::Vector2d(0.2 * random.normal(), 0.2 * random.normal()); };
  std::vector<std::vector<Eigen::Vector2d>> positions(frames);
  for (int t = 0; t < frames; ++t) {
    const double phase = 2 * M_PI * t / frames;
    const Eigen::Rotation2Dd turn_bar(0.3 * std::sin(phase)), turn_cross(-0.5 * std::sin(phase));
    const Eigen::Vector2d shift(2.0 * t, 0);
    for (const auto& p : bar) positions[t].push_back(turn_bar * (p - pivot) + pivot + shift + jitter());
    for (const auto& p : cross) positions[t].push_back(turn_cross * (p - pivot) + pivot + shift + jitter());
  }
  const Trajectories tracks = Trajectories::from_frames(positions);
  const Triangulation tri = triangulate(first_frame(tracks));
  const FilterResult filter = filter_triangles(tracks, tri, FilterOptions{});
  const int num_bar = static_cast<int>(bar.size());
  std::vector<int> label(tracks.num_points(), 2);
  for (int i = 0; i < num_bar; ++i) label[i] = tracks.at(0, i).x() < 100 ? 0 : 1;
  for (const auto& [a, b] : tri.edges) {
    ASSERT_FALSE(label[a] + label[b] == 1) << "the ends must share no edge for the test to mean anything";
  }
  PartsResult r = given_parts(tracks, tri, label);
  group_by_motion(tracks, tri, filter, MotionOptions{}, 1, &r);
  ASSERT_EQ(r.parts.size(), 2u);
  for (int i = 0; i < tracks.num_points(); ++i) EXPECT_EQ(r.part_of_point[i], i < num_bar ? 0 : 1) << i;
}

TEST(Motion, APartAcrossTwoLinksSplitsIntoThem) {
  // The pyramid's mistake that merging cannot undo: one part over the last two links of a
  // chain. No motion fits both: their points are turned away, the rigid edges among them seed
  // a part per link (step 2b), and the refitted motions take every point back to its link.
  const Case c = chain_case(5, 0.5);
  std::vector<int> label = c.scene.part_of_point;
  for (int& l : label) l = std::min(l, 3);
  PartsResult r = given_parts(c.scene.tracks, c.tri, label);
  ASSERT_EQ(r.parts.size(), 4u);
  group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &r);
  ASSERT_EQ(r.parts.size(), 5u);
  const std::map<int, std::set<int>> labels = found_labels(c, r);
  std::set<int> distinct;
  for (const auto& [link, found] : labels) {
    ASSERT_EQ(found.size(), 1u) << "link " << link;
    distinct.insert(*found.begin());
  }
  EXPECT_EQ(distinct.size(), 5u);
  EXPECT_TRUE(r.unassigned.empty());
}

TEST(Motion, BodiesTurningInDepthAreOneAffinePartEachAndNotPlanarOnes) {
  // Two rigid 3D point clouds side by side under an orthographic camera, each turning about its
  // own axis in depth: no planar rigid motion explains either, an affine subspace of dimension 3
  // explains each exactly. Given in fragments, the affine model merges each body's and keeps
  // the bodies apart. Under the planar model the turn it does not explain inflates the noise
  // scale, on which the excess d alone took the two bodies for one (1 part: checked). They stay
  // apart because their relative motion, a steady turn and a steady drift, is a turn about one
  // point (the hinge test, which keeps hinged links apart).
  const int frames = 40, per_body = 60;
  synth::Random random(11, 0);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 2 * per_body; ++i) {
    cloud.emplace_back(80 * random.uniform() - 40, 80 * random.uniform() - 40, 80 * random.uniform() - 40);
  }
  std::vector<std::vector<Eigen::Vector2d>> at(frames);
  for (int t = 0; t < frames; ++t) {
    for (int i = 0; i < 2 * per_body; ++i) {
      const int body = i / per_body;
      const Eigen::Matrix3d turn =
          Eigen::AngleAxisd((body ? -0.02 : 0.015) * t, body ? Eigen::Vector3d(1, 0.3, 0).normalized()
                                                             : Eigen::Vector3d(0.2, 1, 0).normalized())
              .toRotationMatrix();
      const Eigen::Vector3d p = turn * cloud[i];
      at[t].emplace_back(p.x() + 100 + 120 * body + 0.5 * t * body, p.y() + 100);
    }
  }
  const Trajectories tracks = Trajectories::from_frames(at);
  const Triangulation tri = triangulate(first_frame(tracks));
  const FilterResult filter = filter_triangles(tracks, tri, FilterOptions{});
  std::vector<int> label(2 * per_body);
  for (int i = 0; i < 2 * per_body; ++i) label[i] = 3 * (i / per_body) + i % 3;  // three fragments a body
  MotionOptions affine;
  affine.model = MotionModel::kAffine;
  PartsResult r = given_parts(tracks, tri, label);
  const MotionResult m = group_by_motion(tracks, tri, filter, affine, 1, &r);
  EXPECT_LT(m.noise, 1e-6);
  ASSERT_EQ(r.parts.size(), 2u);
  for (int i = 0; i < 2 * per_body; ++i) EXPECT_EQ(r.part_of_point[i], i / per_body) << i;
  PartsResult planar = given_parts(tracks, tri, label);
  const MotionResult p = group_by_motion(tracks, tri, filter, MotionOptions{}, 1, &planar);
  EXPECT_GT(p.noise, 0.1);
  ASSERT_EQ(planar.parts.size(), 2u);
  for (int i = 0; i < 2 * per_body; ++i) EXPECT_EQ(planar.part_of_point[i], i / per_body) << i;
  // Told two, the planar default's step 2c merges under the affine model, every part having the
  // five points its fit needs: each body whole, the two apart. (The planar model's merge puts a
  // fragment of one body with the other.)
  PartsResult told = given_parts(tracks, tri, label);
  group_by_motion(tracks, tri, filter, MotionOptions{}, 1, &told, 1, 2);
  ASSERT_EQ(told.parts.size(), 2u);
  EXPECT_NE(told.part_of_point[0], told.part_of_point[per_body]);
  for (int i = 0; i < 2 * per_body; ++i) EXPECT_EQ(told.part_of_point[i], told.part_of_point[i / per_body * per_body]) << i;
}

TEST(Motion, ToldFewerPartsTheClosestMotionsMergeAndEveryPointHasAPart) {
  // A chain of three links, told two parts: the two links whose motions differ least become one
  // part, the third keeps its own, and every point is labelled. With a point that wanders 20 px
  // a frame, it too is labelled and no link is split; which pair merges is then not asserted:
  // the candidates are judged by a sum of squares, and where the one wandering point lands sways
  // it (the ordered residual kernel's grouping, which merges the other hinged pair, is judged
  // cheaper with it and dearer without).
  for (const bool wandering : {false, true}) {
    SCOPED_TRACE(wandering ? "with a wandering point" : "without");
    Case c = chain_case(3, 0.5);
    const int wanderer = 7;
    synth::Random random(3, 0);
    for (int t = 1; wandering && t < c.scene.tracks.num_frames; ++t) {
      c.scene.tracks.at(t, wanderer) += Eigen::Vector2d(20 * random.normal(), 20 * random.normal());
    }
    PartsResult told = given_parts(c.scene.tracks, c.tri, c.scene.part_of_point), free = told;
    group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &free);
    ASSERT_EQ(free.parts.size(), 3u);
    if (wandering) {
      EXPECT_EQ(free.part_of_point[wanderer], -1);
    }
    group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &told, 1, 2);
    ASSERT_EQ(told.parts.size(), 2u);
    EXPECT_TRUE(told.unassigned.empty());
    EXPECT_GE(told.part_of_point[wanderer], 0);
    std::map<int, std::set<int>> parts_of_link, links_of_part;
    for (size_t i = 0; i < told.part_of_point.size(); ++i) {
      if (static_cast<int>(i) != wanderer) parts_of_link[c.scene.part_of_point[i]].insert(told.part_of_point[i]);
    }
    for (const auto& [link, found] : parts_of_link) {
      ASSERT_EQ(found.size(), 1u) << "link " << link;  // no link split
      links_of_part[*found.begin()].insert(link);
    }
    ASSERT_EQ(links_of_part.size(), 2u);
    if (wandering) continue;
    // The merged pair moves least apart: its relative turn is the least of the hinged pairs'.
    const std::set<int>& pair = links_of_part.begin()->second.size() == 2 ? links_of_part.begin()->second
                                                                           : links_of_part.rbegin()->second;
    ASSERT_EQ(pair.size(), 2u);
    auto relative_turn = [&](int a, int b) {
      double sum = 0;
      for (int t = 0; t < c.scene.tracks.num_frames; ++t) {
        const double d =
            (c.scene.angle[a][t] - c.scene.angle[a][0]) - (c.scene.angle[b][t] - c.scene.angle[b][0]);
        sum += d * d;
      }
      return sum;
    };
    const int a = *pair.begin(), b = *pair.rbegin();
    for (int x = 0; x < 2; ++x) {
      if (std::make_pair(x, x + 1) != std::make_pair(a, b)) {
        EXPECT_LT(relative_turn(a, b), relative_turn(x, x + 1)) << a << b << " vs " << x << x + 1;
      }
    }
  }
}

TEST(Motion, ToldMorePartsThanFoundAFinerScaleSplitsThem) {
  // One part over both links of a chain, and scales so loose that one motion explains both:
  // not told, it stays one part. Told two, the rounds rerun on finer scales until the link its
  // motion does not follow is turned away and re-seeded.
  const Case c = chain_case(2, 0.5);
  std::vector<int> one(c.scene.part_of_point.size(), 0);
  MotionOptions loose;
  loose.merge_scale = loose.assign_scale = 100;
  PartsResult free = given_parts(c.scene.tracks, c.tri, one), told = free;
  group_by_motion(c.scene.tracks, c.tri, c.filter, loose, 1, &free);
  EXPECT_EQ(free.parts.size(), 1u);
  group_by_motion(c.scene.tracks, c.tri, c.filter, loose, 1, &told, 1, 2);
  ASSERT_EQ(told.parts.size(), 2u);
  EXPECT_TRUE(told.unassigned.empty());
  const std::map<int, std::set<int>> labels = found_labels(c, told);
  ASSERT_EQ(labels.size(), 2u);
  for (const auto& [link, found] : labels) EXPECT_EQ(found.size(), 1u) << "link " << link;
  EXPECT_NE(*labels.at(0).begin(), *labels.at(1).begin());
}

// The RMS over frames and over the link's corners of the distance between where `part`'s
// frames carry each corner from frame 0 and where the link carries it.
double frame_error(const synth::Scene& scene, const synth::ChainSceneOptions& o, const Part& part) {
  double sum = 0;
  int n = 0;
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0, 0), Eigen::Vector2d(o.length, 0),
                                  Eigen::Vector2d(0, o.width), Eigen::Vector2d(o.length, o.width)}) {
    auto truth = [&](int t) { return Eigen::Vector2d(scene.hinge[0][t] + Eigen::Rotation2Dd(scene.angle[0][t]) * q); };
    const Eigen::Vector2d local = part.to_part(0, truth(0));
    for (int t = 0; t < o.frames; ++t, ++n) sum += (part.to_world(t, local) - truth(t)).squaredNorm();
  }
  return std::sqrt(sum / n);
}

TEST(Motion, RefittedFramesUseTheTracksThatMissFrames) {
  // One link, two of its tracks seen throughout and every other one unseen over a third of the
  // frames (a different third each): frames from the two alone follow their noise; refitted to
  // every track over the frames each is seen in, they follow the link. Without noise both are
  // exact, so the refit's positions of the incomplete tracks are consistent.
  for (const double sigma : {0.0, 1.0}) {
    synth::ChainSceneOptions o = synth::chain_options(1, 90, sigma);
    synth::Scene scene = synth::make_chain(o);
    Trajectories& tracks = scene.tracks;
    const int frames = tracks.num_frames, n = tracks.num_points();
    ASSERT_GE(n, 20);
    tracks.seen.assign(static_cast<size_t>(n) * frames, 1);
    for (int i = 2; i < n; ++i) {
      const int first = (i * 37) % (frames - frames / 3);
      for (int t = first; t < first + frames / 3; ++t) {
        tracks.seen[static_cast<size_t>(i) * frames + t] = 0;
        tracks.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
      }
    }
    Part two, every;
    fit_rigid_frames(tracks, {0, 1}, &two);
    const double before = frame_error(scene, o, two);
    std::vector<TrackRef> refs;
    for (int i = 0; i < n; ++i) refs.push_back({&tracks, i});
    fit_part_frames(refs, &every);
    const double after = frame_error(scene, o, every);
    if (sigma == 0) {
      EXPECT_LT(before, 1e-9);
      EXPECT_LT(after, 1e-9);
    } else {
      EXPECT_LT(after, 0.4 * before) << before << " px from two tracks, " << after << " px refitted";
    }
  }
}

TEST(Motion, SameResultAtAnyThreadCountAndNothingWhenOff) {
  const Case c = chain_case(4, 1.0);
  std::vector<int> label(c.scene.part_of_point.size());
  for (size_t i = 0; i < label.size(); ++i) label[i] = 3 * c.scene.part_of_point[i] + static_cast<int>(i % 3);
  PartsResult one = given_parts(c.scene.tracks, c.tri, label), two = one, off = one;
  const MotionResult m1 = group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &one, 1);
  const MotionResult m2 = group_by_motion(c.scene.tracks, c.tri, c.filter, MotionOptions{}, 1, &two, 2);
  EXPECT_EQ(m1.noise, m2.noise);
  EXPECT_EQ(m1.merges, m2.merges);
  EXPECT_EQ(one.part_of_point, two.part_of_point);
  ASSERT_EQ(one.parts.size(), two.parts.size());
  for (size_t p = 0; p < one.parts.size(); ++p) {
    EXPECT_EQ(one.parts[p].triangles, two.parts[p].triangles);
    EXPECT_EQ(one.parts[p].orientation, two.parts[p].orientation);
  }
  MotionOptions disabled;
  disabled.enabled = false;
  const std::vector<int> before = off.part_of_point;
  group_by_motion(c.scene.tracks, c.tri, c.filter, disabled, 1, &off);
  EXPECT_EQ(off.part_of_point, before);
}

TEST(Motion, SettingsAreCheckedByName) {
  MotionOptions o;
  o.merge_scale = 0;
  EXPECT_NE(o.validate().find("merge_scale"), std::string::npos) << o.validate();
  o = MotionOptions{};
  o.assign_scale = 101;
  EXPECT_NE(o.validate().find("assign_scale"), std::string::npos) << o.validate();
  EXPECT_EQ(MotionOptions{}.validate(), "");
}

}  // namespace
}  // namespace armature
