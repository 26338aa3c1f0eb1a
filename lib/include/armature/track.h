// Feature tracks from a video: the paper's input (Sec. 4 tracks with KLT), made here with OpenCV.
//
// Per frame, in order:
//   1. Live tracks move by pyramidal Lucas–Kanade (calcOpticalFlowPyrLK) from the previous frame;
//      each is tracked back again and kept only where the forward–backward error is at most
//      fb_threshold px (Kalal et al. 2010), its status is good, it stays inside the image, and
//      its window's content correlates with the previous frame's (normalised cross-correlation
//      at least min_correlation): a point that a moving body covers or uncovers changes its
//      window abruptly, and would otherwise be dragged along by the body's edge.
//      A track that fails ends there: a point once lost does not come back under its id.
//   2. Every detect_every frames (and in frame 0), new Shi–Tomasi corners (goodFeaturesToTrack,
//      quality relative to the frame's best corner) start new tracks, at least min_distance px
//      from every live track, up to max_corners live tracks in all.
// Tracks seen in fewer than min_length frames are left out. Ids count from 0 in the order tracks
// started. The result has gaps (Trajectories::seen) wherever a track was not yet started or
// already lost. Same frames, same tracks (OpenCV's tracker is deterministic per point).
#pragma once

#include "armature/settings.h"
#include "armature/types.h"

#include <opencv2/core.hpp>

#include <functional>
#include <string>
#include <vector>

namespace armature {

struct TrackOptions {
  int max_corners = 3000;     // live tracks at most, [1, 1000000]
  double quality = 0.01;      // Shi–Tomasi quality level, relative to the best corner, (0, 1)
  double min_distance = 5;    // px between a new corner and any live track, [1, 100]
  // Lucas–Kanade window side, px, odd, [5, 101]. Smaller than OpenCV's samples' 21: a window
  // that reaches across a thin body's edge follows the edge, not the point (BENCH_NOTES).
  int window = 11;
  int levels = 3;             // pyramid levels above the image, [0, 8]
  double fb_threshold = 1;    // forward–backward error beyond which a track is lost, px, (0, 100]
  double min_correlation = 0.9;  // least NCC of a track's window with its previous one, [-1, 1]
  int detect_every = 5;       // frames between detections, [1, 100000]
  int min_length = 2;         // shortest track kept, frames, [2, 100000]

  std::string validate() const;
};

// max_corners, quality, min_distance, window, levels, fb_threshold, min_correlation, detect_every,
// min_length.
const SettingsTable<TrackOptions>& track_settings();

struct TrackCounts {
  int frames = 0;
  int started = 0;  // tracks begun
  int lost = 0;     // tracks ended before the last frame
  int kept = 0;     // tracks of at least min_length frames: those returned
};

class Tracker {
 public:
  explicit Tracker(const TrackOptions& options);
  // The next frame: 8-bit grey or BGR, every frame of one size. Throws Error on a frame of
  // another size or type.
  void add(const cv::Mat& frame);
  // The tracks so far. Throws Error when there are none (nothing trackable, or every track
  // shorter than min_length), saying which.
  Trajectories tracks(TrackCounts* counts = nullptr) const;

 private:
  struct Track {
    int start = 0;
    std::vector<cv::Point2f> p;
  };
  TrackOptions options_;
  cv::Mat previous_;
  std::vector<cv::Mat> previous_pyramid_;
  std::vector<Track> tracks_;
  std::vector<int> live_;  // indices into tracks_
  int frames_ = 0;
  int lost_ = 0;
};

// The image files of a folder (.png, .jpg, .jpeg, .bmp, .tif, .tiff, .pgm, .ppm, any case; not
// hidden ones), in name order: a video as a folder of frames. Throws Error naming the folder
// when it cannot be listed or holds no image.
std::vector<std::string> image_files(const std::string& dir);

// The frames of a video file (anything OpenCV's video I/O reads) or of a folder of images
// (.png, .jpg, .jpeg, .bmp, .tif, .tiff, .pgm, .ppm, in name order), tracked. `progress`, when
// given, is called after each frame with (frames done, frames in all or 0 when unknown). Throws
// Error naming the path when it cannot be read, holds no frame, or gives no track.
Trajectories track_video(const std::string& path, const TrackOptions& options, TrackCounts* counts = nullptr,
                         const std::function<void(int, int)>& progress = {});

}  // namespace armature
