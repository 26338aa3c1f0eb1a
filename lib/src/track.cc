// KLT tracks from frames: Shi–Tomasi corners, pyramidal Lucas–Kanade, forward–backward check.
#include "armature/track.h"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

namespace armature {

const SettingsTable<TrackOptions>& track_settings() {
  static const SettingsTable<TrackOptions> table = {
      member_setting("max_corners", &TrackOptions::max_corners, "", {1, 1000000}, "Live tracks at most"),
      member_setting("quality", &TrackOptions::quality, "", {0, 1, true, true},
                     "Shi-Tomasi quality level, relative to the frame's best corner"),
      member_setting("min_distance", &TrackOptions::min_distance, "px", {1, 100},
                     "Least distance of a new corner from any live track"),
      member_setting("window", &TrackOptions::window, "px", {5, 101}, "Lucas-Kanade window side (odd)"),
      member_setting("levels", &TrackOptions::levels, "", {0, 8}, "Pyramid levels above the image"),
      member_setting("fb_threshold", &TrackOptions::fb_threshold, "px", {0, 100, true, false},
                     "Forward-backward error beyond which a track is lost"),
      member_setting("min_correlation", &TrackOptions::min_correlation, "", {-1, 1},
                     "Least normalised cross-correlation of a track's window with the previous frame's"),
      member_setting("detect_every", &TrackOptions::detect_every, "frames", {1, 100000},
                     "Frames between detections of new corners"),
      member_setting("min_length", &TrackOptions::min_length, "frames", {2, 100000}, "Shortest track kept"),
  };
  return table;
}

std::string TrackOptions::validate() const {
  std::string error = validate_settings(track_settings(), *this);
  if (window % 2 == 0) error += (error.empty() ? "" : "\n") + std::string("window: must be odd, got ") + std::to_string(window);
  return error;
}

Tracker::Tracker(const TrackOptions& options) : options_(options) {
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
}

void Tracker::add(const cv::Mat& frame) {
  if (frame.empty() || frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3)) {
    throw Error("frame " + std::to_string(frames_) + ": expected an 8-bit grey or colour image");
  }
  cv::Mat grey;
  if (frame.channels() == 3) {
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = frame.clone();
  }
  if (!previous_.empty() && grey.size() != previous_.size()) {
    throw Error("frame " + std::to_string(frames_) + ": " + std::to_string(grey.cols) + " x " +
                std::to_string(grey.rows) + " px, the earlier frames are " + std::to_string(previous_.cols) +
                " x " + std::to_string(previous_.rows));
  }
  const cv::Size window(options_.window, options_.window);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(grey, pyramid, window, options_.levels);
  const int t = frames_;

  if (!live_.empty()) {
    std::vector<cv::Point2f> from, to, back;
    for (int k : live_) from.push_back(tracks_[k].p.back());
    std::vector<uchar> forward_ok, backward_ok;
    std::vector<float> error;
    const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    cv::calcOpticalFlowPyrLK(previous_pyramid_, pyramid, from, to, forward_ok, error, window, options_.levels, stop);
    back = from;
    cv::calcOpticalFlowPyrLK(pyramid, previous_pyramid_, to, back, backward_ok, error, window, options_.levels, stop,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
    std::vector<int> still;
    cv::Mat before, after, correlation;
    for (size_t k = 0; k < live_.size(); ++k) {
      const cv::Point2f p = to[k];
      const bool inside = p.x >= 0 && p.y >= 0 && p.x <= grey.cols - 1 && p.y <= grey.rows - 1;
      const double fb = std::hypot(back[k].x - from[k].x, back[k].y - from[k].y);
      bool alike = false;
      if (forward_ok[k] && backward_ok[k] && inside && fb <= options_.fb_threshold) {
        cv::getRectSubPix(previous_, window, from[k], before, CV_32F);
        cv::getRectSubPix(grey, window, p, after, CV_32F);
        cv::matchTemplate(after, before, correlation, cv::TM_CCOEFF_NORMED);
        alike = correlation.at<float>(0, 0) >= options_.min_correlation;
      }
      if (alike) {
        tracks_[live_[k]].p.push_back(p);
        still.push_back(live_[k]);
      } else {
        ++lost_;
      }
    }
    live_ = std::move(still);
  }

  const int room = options_.max_corners - static_cast<int>(live_.size());
  if (t % options_.detect_every == 0 && room > 0) {
    cv::Mat mask(grey.size(), CV_8UC1, cv::Scalar(255));
    const int radius = static_cast<int>(std::ceil(options_.min_distance));
    for (int k : live_) cv::circle(mask, tracks_[k].p.back(), radius, cv::Scalar(0), cv::FILLED);
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(grey, corners, room, options_.quality, options_.min_distance, mask);
    if (!corners.empty()) {
      cv::cornerSubPix(grey, corners, cv::Size(3, 3), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01));
    }
    for (const cv::Point2f& c : corners) {
      live_.push_back(static_cast<int>(tracks_.size()));
      tracks_.push_back({t, {c}});
    }
  }
  previous_ = grey;
  previous_pyramid_ = std::move(pyramid);
  ++frames_;
}

Trajectories Tracker::tracks(TrackCounts* counts) const {
  std::vector<int> kept;
  for (size_t k = 0; k < tracks_.size(); ++k) {
    if (static_cast<int>(tracks_[k].p.size()) >= options_.min_length) kept.push_back(static_cast<int>(k));
  }
  if (counts) *counts = {frames_, static_cast<int>(tracks_.size()), lost_, static_cast<int>(kept.size())};
  if (frames_ == 0) throw Error("no frame to track");
  if (tracks_.empty()) {
    throw Error("nothing trackable: no corner of quality " + std::to_string(options_.quality) +
                " in any frame where corners were looked for");
  }
  if (kept.empty()) {
    throw Error("every one of the " + std::to_string(tracks_.size()) + " tracks started was lost within " +
                std::to_string(options_.min_length - 1) + " frame(s) (min_length " +
                std::to_string(options_.min_length) + ")");
  }
  Trajectories out;
  out.num_frames = frames_;
  out.p_image.assign(kept.size() * frames_, Eigen::Vector2d::Constant(std::nan("")));
  out.seen.assign(kept.size() * frames_, 0);
  bool complete = true;
  for (size_t i = 0; i < kept.size(); ++i) {
    const Track& track = tracks_[kept[i]];
    out.point_ids.push_back(static_cast<int>(i));
    complete = complete && static_cast<int>(track.p.size()) == frames_;
    for (size_t k = 0; k < track.p.size(); ++k) {
      const size_t slot = i * frames_ + track.start + k;
      out.p_image[slot] = {track.p[k].x, track.p[k].y};
      out.seen[slot] = 1;
    }
  }
  if (complete) out.seen.clear();
  return out;
}

std::vector<std::string> image_files(const std::string& dir) {
  namespace fs = std::filesystem;
  static const std::set<std::string> kImages = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"};
  std::error_code ec;
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && kImages.count(ext) && e.path().filename().string()[0] != '.') {
      files.push_back(e.path().string());
    }
  }
  if (ec) throw Error(dir + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(dir + ": a folder without images (.png, .jpg, .bmp, .tif, .pgm, .ppm)");
  return files;
}

Trajectories track_video(const std::string& path, const TrackOptions& options, TrackCounts* counts,
                         const std::function<void(int, int)>& progress) {
  namespace fs = std::filesystem;
  Tracker tracker(options);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file or folder");
  try {
    if (fs::is_directory(path, ec)) {
      const std::vector<std::string> files = image_files(path);
      for (size_t k = 0; k < files.size(); ++k) {
        const cv::Mat frame = cv::imread(files[k], cv::IMREAD_GRAYSCALE);
        if (frame.empty()) throw Error(files[k] + ": cannot read the image");
        try {
          tracker.add(frame);
        } catch (const Error& e) {
          throw Error(files[k] + ": " + e.what());
        }
        if (progress) progress(static_cast<int>(k) + 1, static_cast<int>(files.size()));
      }
    } else {
      // File back ends only, FFmpeg first (any container and codec it has), then OpenCV's own
      // Motion JPEG reader: CAP_ANY would also start the camera back ends, whose libraries (libusb)
      // leak at start-up. OpenCV logs each back end's failure; the message below says it once.
      const cv::utils::logging::LogLevel level = cv::utils::logging::getLogLevel();
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
      cv::VideoCapture video;
      for (const int api : {cv::CAP_FFMPEG, cv::CAP_OPENCV_MJPEG}) {
        if (video.open(path, api)) break;
      }
      cv::utils::logging::setLogLevel(level);
      if (!video.isOpened()) throw Error(path + ": cannot read it as a video (OpenCV's video I/O cannot open it)");
      const double total = video.get(cv::CAP_PROP_FRAME_COUNT);
      cv::Mat frame;
      int done = 0;
      while (video.read(frame)) {
        tracker.add(frame);
        ++done;
        if (progress) progress(done, total > 0 ? static_cast<int>(total) : 0);
      }
      if (done == 0) throw Error(path + ": a video without frames");
    }
    return tracker.tracks(counts);
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw Error(path + ": " + what);
  } catch (const cv::Exception& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace armature
