// The video path: rendered frames, KLT tracks, their truth from the label maps, and the method
// on them.
#include "armature/track.h"

#include "armature/eval/score.h"
#include "armature/extract.h"
#include "armature/synth/generate.h"
#include "armature/synth/render.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace armature {
namespace {

synth::SynthOutput chain_scene(int frames, uint64_t seed) {
  synth::SynthOptions o;
  o.scene = "chain";
  o.params = {{"links", 3}};
  o.frames = frames;
  o.seed = seed;
  return synth::generate(o);
}

// Renders every frame, tracks it, and labels the tracks from the label maps, in memory.
struct Tracked {
  Trajectories tracks;
  synth::Truth truth;
  TrackCounts counts;
};

Tracked render_and_track(const synth::SynthOutput& scene, const synth::RenderOptions& render = {},
                         const TrackOptions& options = {}) {
  const synth::VideoRenderer renderer(scene.scene, scene.simulation, scene.features, render);
  Tracker tracker(options);
  std::vector<cv::Mat> maps(renderer.frames());
  for (int t = 0; t < renderer.frames(); ++t) {
    cv::Mat image;
    renderer.render(t, &image, &maps[t]);
    tracker.add(image);
  }
  Tracked out;
  out.tracks = tracker.tracks(&out.counts);
  out.truth = synth::label_tracks(scene.truth, out.tracks, [&](int t, int x, int y) {
    return x < 0 || y < 0 || x >= maps[t].cols || y >= maps[t].rows ? 0 : maps[t].at<uint16_t>(y, x);
  });
  return out;
}

TEST(Render, LabelMapsAreWhereTheSimulatedPointsAre) {
  // Every simulated feature point lies on its own link's label in every frame, or on a link
  // drawn after its own that covers it there (a child turning over its parent's end).
  const synth::SynthOutput scene = chain_scene(20, 4);
  const synth::VideoRenderer renderer(scene.scene, scene.simulation, scene.features, {});
  int on = 0, covered = 0, all = 0;
  for (int t = 0; t < renderer.frames(); ++t) {
    cv::Mat image, labels;
    renderer.render(t, &image, &labels);
    ASSERT_EQ(image.type(), CV_8UC3);
    ASSERT_EQ(labels.size(), image.size());
    for (int i = 0; i < scene.tracks.num_points(); ++i) {
      const Eigen::Vector2d p = scene.tracks.at(t, i);
      ++all;
      // A point within half a pixel of its box's edge may round to the pixel beside it.
      const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
      const int own = scene.truth.points[i].part + 1, label = labels.at<uint16_t>(y, x);
      bool near = false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) near = near || labels.at<uint16_t>(y + dy, x + dx) == own;
      }
      on += near;
      covered += !near && label > own && label <= 3;
    }
  }
  EXPECT_EQ(on + covered, all);
  EXPECT_GE(on, 0.9 * all) << on << " of " << all;
}

TEST(Render, SameSeedSamePixels) {
  const synth::SynthOutput scene = chain_scene(5, 2);
  synth::RenderOptions o;
  o.blur = 0.8;
  const synth::VideoRenderer a(scene.scene, scene.simulation, scene.features, o);
  const synth::VideoRenderer b(scene.scene, scene.simulation, scene.features, o);
  cv::Mat x, y;
  a.render(3, &x);
  b.render(3, &y);
  EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0);
  a.render(4, &y);
  EXPECT_GT(cv::norm(x, y, cv::NORM_L1), 0) << "the frames move";
}

TEST(Track, FollowsATranslatingTextureToATenthOfAPixel) {
  // A random texture shifted by a known sub-pixel amount per frame: every track kept moves with it.
  cv::Mat texture(400, 400, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::resize(texture, texture, cv::Size(1600, 1600), 0, 0, cv::INTER_NEAREST);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.0);
  Tracker tracker(TrackOptions{});
  const int frames = 12;
  const cv::Point2d step(1.7, -0.9);
  for (int t = 0; t < frames; ++t) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, step.x * t - 400, 0, 1, step.y * t - 400);
    cv::Mat frame;
    cv::warpAffine(texture, frame, shift, cv::Size(320, 240), cv::INTER_LINEAR);
    tracker.add(frame);
  }
  TrackCounts counts;
  const Trajectories tracks = tracker.tracks(&counts);
  EXPECT_EQ(counts.frames, frames);
  ASSERT_GT(tracks.num_points(), 100);
  std::vector<double> errors;
  for (int i = 0; i < tracks.num_points(); ++i) {
    int first = 0;
    while (!tracks.visible(first, i)) ++first;
    for (int t = first; t < frames && tracks.visible(t, i); ++t) {
      const Eigen::Vector2d expected = tracks.at(first, i) + (t - first) * Eigen::Vector2d(step.x, step.y);
      errors.push_back((tracks.at(t, i) - expected).norm());
    }
  }
  ASSERT_GT(errors.size(), 100u * frames / 2);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.03);
  EXPECT_LT(errors[errors.size() * 95 / 100], 0.1);
  EXPECT_LT(errors.back(), 1.5) << "the forward-backward check (1 px) drops a track that slips";
}

TEST(Track, RenderedChainGivesItsPartsAndJoints) {
  // Issue 14's target: a rendered 3-link chain, tracked and extracted, finds every link as a
  // part and both joints, within 3 px.
  const synth::SynthOutput scene = chain_scene(80, 2);
  const Tracked tracked = render_and_track(scene);
  EXPECT_GT(tracked.counts.lost, 0) << "bodies cross the background, so some tracks end";
  const Model model = extract(tracked.tracks, ExtractOptions{});
  const eval::Metrics m = eval::score(tracked.truth, model);
  EXPECT_EQ(m.grouping.over_segmented, 0);
  EXPECT_EQ(m.grouping.under_segmented, 0);
  EXPECT_EQ(m.joints.true_joints, 2);
  EXPECT_EQ(m.joints.matched, 2);
  EXPECT_LT(m.joints.error_max, 3.0);
}

TEST(Track, UnreadableInputIsAnErrorNamingIt) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("armature_track_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "empty");
  fs::create_directories(dir / "blank");
  fs::create_directories(dir / "sizes");
  auto expect_error = [](const std::string& path, const std::string& what) {
    try {
      track_video(path, TrackOptions{});
      ADD_FAILURE() << path << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
    }
  };
  expect_error((dir / "none.avi").string(), "no such file or folder");
  expect_error((dir / "empty").string(), "a folder without images");
  std::ofstream((dir / "text.avi").string()) << "not a video\n";
  expect_error((dir / "text.avi").string(), "cannot read it as a video");
  for (int t = 0; t < 3; ++t) {
    cv::imwrite((dir / "blank" / (std::to_string(t) + ".png")).string(), cv::Mat(60, 80, CV_8UC1, cv::Scalar(90)));
  }
  expect_error((dir / "blank").string(), "nothing trackable");
  // Every corner of frame 0 is gone in frames 1 and 2 (flat grey): every track is lost.
  fs::create_directories(dir / "jump");
  cv::Mat texture(120, 160, CV_8UC1);
  cv::RNG(1).fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::resize(texture, texture, cv::Size(640, 480), 0, 0, cv::INTER_NEAREST);
  cv::imwrite((dir / "jump" / "0.png").string(), texture);
  for (int t = 1; t < 3; ++t) {
    cv::imwrite((dir / "jump" / (std::to_string(t) + ".png")).string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  }
  expect_error((dir / "jump").string(), "tracks started was lost within 1 frame(s)");
  cv::imwrite((dir / "sizes" / "0.png").string(), cv::Mat(60, 80, CV_8UC1, cv::Scalar(90)));
  cv::imwrite((dir / "sizes" / "1.png").string(), cv::Mat(70, 80, CV_8UC1, cv::Scalar(90)));
  expect_error((dir / "sizes").string(), "the earlier frames are 80 x 60");
  fs::remove_all(dir);
  TrackOptions bad;
  bad.window = 12;
  EXPECT_THROW(Tracker{bad}, Error);
}

}  // namespace
}  // namespace armature
