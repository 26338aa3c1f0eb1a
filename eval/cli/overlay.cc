// Overlay rendering with OpenCV.
#include "overlay.h"

#include "armature/json.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace armature::cli {
namespace {

// The true joints' colour, which no part has: part hues avoid the greens around it.
const cv::Scalar kTrueJoint(60, 220, 60);

cv::Scalar part_colour(int part) {
  // Hues spread by the golden ratio over OpenCV's 0..180 less the greens [40, 90); a second,
  // paler round from the tenth part on, so that 20 parts stay apart.
  const double hue = std::fmod(90 + std::fmod(part * 0.6180339887 * 130, 130.0), 180.0);
  const int round = (part / 10) % 2;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, round ? 120 : 210, round ? 210 : 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

std::string lower_case(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour, double scale = 0.45) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

void draw_frame(cv::Mat& img, const OverlayInput& in, int t, double sx, double sy) {
  const Trajectories& tracks = *in.tracks;
  const int shift = 2;  // sub-pixel drawing: coordinates carry 2 fractional bits
  auto px = [sx, sy](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * sx * 4)), static_cast<int>(std::lround(p.y() * sy * 4)));
  };
  std::map<int, int> index_of;
  for (int i = 0; i < tracks.num_points(); ++i) index_of[tracks.point_ids[i]] = i;
  std::vector<int> part_of(tracks.num_points(), -1);
  int seen = 0;
  for (int i = 0; i < tracks.num_points(); ++i) seen += tracks.visible(t, i);
  // Dots shrink as points crowd: about a third of their mean spacing, 1.5 to 3 px.
  const double radius = std::clamp(0.3 * std::sqrt(static_cast<double>(img.cols) * img.rows / std::max(1, seen)), 1.5, 3.0);
  std::vector<Eigen::Vector2d> centre;
  // The triangulation under everything, as the paper's Fig. 5: relevant edges light, separating
  // ones dark.
  for (const OverlayInput::Edge& e : in.edges) {
    const int a = index_of.at(e.a), b = index_of.at(e.b);
    if (!tracks.visible(t, a) || !tracks.visible(t, b)) continue;
    cv::line(img, px(tracks.at(t, a)), px(tracks.at(t, b)), e.relevant ? cv::Scalar(170, 170, 170) : cv::Scalar(75, 75, 75),
             1, cv::LINE_AA, shift);
  }
  if (in.model) {
    for (const ModelPart& part : in.model->parts) {
      const cv::Scalar colour = part_colour(part.id) * 0.55;
      for (const auto& tri : part.triangles) {
        const bool all_seen = tracks.visible(t, index_of.at(tri[0])) && tracks.visible(t, index_of.at(tri[1])) &&
                              tracks.visible(t, index_of.at(tri[2]));
        for (int k = 0; k < 3 && all_seen; ++k) {
          cv::line(img, px(tracks.at(t, index_of.at(tri[k]))), px(tracks.at(t, index_of.at(tri[(k + 1) % 3]))),
                   colour, 1, cv::LINE_AA, shift);
        }
      }
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      int count = 0;
      for (int id : part.points) {
        const int i = index_of.at(id);
        part_of[i] = part.id;
        if (tracks.visible(t, i)) sum += tracks.at(t, i), ++count;
      }
      centre.push_back(count ? Eigen::Vector2d(sum / count) : Eigen::Vector2d::Constant(std::nan("")));
    }
  }
  for (int i = 0; i < tracks.num_points(); ++i) {
    if (!tracks.visible(t, i)) continue;
    const cv::Scalar colour = part_of[i] < 0 ? cv::Scalar(140, 140, 140) : part_colour(part_of[i]);
    cv::circle(img, px(tracks.at(t, i)), static_cast<int>(radius * 4), colour, cv::FILLED, cv::LINE_AA, shift);
  }
  if (in.model) {
    // The tree: from each parent's centre through their joint to the child's.
    for (const auto& [parent, child] : in.model->tree) {
      for (const ModelJoint& j : in.model->joints) {
        if (std::set<int>(j.parts.begin(), j.parts.end()) != std::set<int>{parent, child}) continue;
        for (int p : {parent, child}) {
          if (centre[p].allFinite() && j.track.at(t).allFinite()) {
            cv::line(img, px(centre[p]), px(j.track.at(t)), cv::Scalar(235, 235, 235), 1, cv::LINE_AA, shift);
          }
        }
      }
    }
  }
  for (const auto& truth : in.true_joint_tracks) {
    cv::circle(img, px(truth.at(t)), 7 * 4, kTrueJoint, 2, cv::LINE_AA, shift);
  }
  if (in.model) {
    for (size_t k = 0; k < in.model->joints.size(); ++k) {
      if (!in.model->joints[k].track.at(t).allFinite()) continue;  // not seen in this frame
      const cv::Point c = px(in.model->joints[k].track.at(t));
      const int r = 9 * 4;
      cv::line(img, c - cv::Point(r, r), c + cv::Point(r, r), cv::Scalar(255, 255, 255), 2, cv::LINE_AA, shift);
      cv::line(img, c - cv::Point(r, -r), c + cv::Point(r, -r), cv::Scalar(255, 255, 255), 2, cv::LINE_AA, shift);
      label(img, "j" + std::to_string(k), cv::Point(c.x / 4 + 10, c.y / 4 - 6), cv::Scalar(255, 255, 255), 0.4);
    }
    for (size_t p = 0; p < centre.size(); ++p) {
      if (!centre[p].allFinite()) continue;
      const cv::Point c = px(centre[p]);
      label(img, std::to_string(p), cv::Point(c.x / 4 - 4, c.y / 4 + 4), part_colour(static_cast<int>(p)));
    }
  }
  label(img, "frame " + std::to_string(t), cv::Point(10, 22), cv::Scalar(230, 230, 230), 0.6);
  // The legend.
  const int x = img.cols - 190;
  int y = 18;
  auto row = [&](const std::string& text) {
    label(img, text, cv::Point(x + 22, y + 4), cv::Scalar(230, 230, 230), 0.4);
    y += 17;
  };
  cv::circle(img, cv::Point(x + 8, y), 4, part_colour(0), cv::FILLED, cv::LINE_AA);
  row("point of part N (colour)");
  cv::circle(img, cv::Point(x + 8, y), 4, cv::Scalar(140, 140, 140), cv::FILLED, cv::LINE_AA);
  row("point in no part");
  cv::line(img, cv::Point(x + 3, y - 5), cv::Point(x + 13, y + 5), cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  cv::line(img, cv::Point(x + 3, y + 5), cv::Point(x + 13, y - 5), cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  row("joint jK found; lines: tree");
  if (!in.edges.empty()) {
    cv::line(img, cv::Point(x + 1, y), cv::Point(x + 15, y), cv::Scalar(170, 170, 170), 1, cv::LINE_AA);
    row("edge: relevant");
    cv::line(img, cv::Point(x + 1, y), cv::Point(x + 15, y), cv::Scalar(75, 75, 75), 1, cv::LINE_AA);
    row("edge: separating");
  }
  if (!in.true_joint_tracks.empty()) {
    cv::circle(img, cv::Point(x + 8, y), 6, kTrueJoint, 2, cv::LINE_AA);
    row("true joint");
  }
}

}  // namespace

cv::Mat overlay_frame(const OverlayInput& in, int t, int width, int height) {
  if (t < 0 || t >= in.tracks->num_frames) {
    throw Error("overlay: frame " + std::to_string(t) + " is outside 0.." + std::to_string(in.tracks->num_frames - 1));
  }
  cv::Mat img;
  int image_width = in.image_width, image_height = in.image_height;
  if (in.frame_image) {
    const cv::Mat frame = in.frame_image(t);
    image_width = frame.cols;
    image_height = frame.rows;
    cv::resize(frame, img, cv::Size(width > 0 ? width : frame.cols, height > 0 ? height : frame.rows), 0, 0,
               cv::INTER_AREA);
    img = img * 0.6;  // dimmed, so that the drawing stands out
  } else {
    img = cv::Mat(height > 0 ? height : image_height, width > 0 ? width : image_width, CV_8UC3, cv::Scalar(30, 30, 30));
  }
  draw_frame(img, in, t, static_cast<double>(img.cols) / image_width, static_cast<double>(img.rows) / image_height);
  return img;
}

void write_overlay_picture(const OverlayInput& in, const std::vector<int>& frames, int width, int height,
                       const std::string& path, const std::string& format) {
  // The type is checked before anything is drawn, so that a wrong one costs nothing.
  const std::string given = path == "-" ? std::string(".png") : std::filesystem::path(path).extension().string();
  const std::string ext = lower_case(format.empty() ? given : "." + format);
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp" && ext != ".tif" && ext != ".tiff") {
    throw Error(path + ": unknown picture type '" + ext + "' (expected .png, .jpg, .jpeg, .bmp, .tif or .tiff)");
  }
  if (frames.empty()) throw Error("overlay: no frame to draw");
  std::vector<cv::Mat> tiles;
  for (int t : frames) tiles.push_back(overlay_frame(in, t, width, height));
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  std::vector<uchar> bytes;
  if (!cv::imencode(ext, strip, bytes)) throw Error(path + ": " + ext + " encoding failed");
  write_text_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

bool video_is_mp4(const std::string& path) {
  const std::string ext = lower_case(std::filesystem::path(path).extension().string());
  // Motion JPEG in AVI by OpenCV's own writer, which every build has; MPEG-4 through FFmpeg.
  // Debian's OpenCV 4.6 has no GIF encoder.
  if (ext != ".avi" && ext != ".mp4") {
    throw Error(path + ": unknown video type '" + ext + "' (expected .avi, Motion JPEG, or .mp4, MPEG-4; " +
                "this OpenCV writes no .gif)");
  }
  return ext == ".mp4";
}

void write_overlay_video(const OverlayInput& in, int width, int height, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path final(path);
  const bool mp4 = video_is_mp4(path);
  const std::string ext = final.extension().string();
  // The temporary name keeps the extension: FFmpeg picks its container by it.
  const fs::path tmp = final.parent_path() / (".tmp." + final.filename().string() + ext);
  const cv::Mat first = overlay_frame(in, 0, width, height);
  cv::VideoWriter video(tmp.string(), mp4 ? cv::CAP_FFMPEG : cv::CAP_OPENCV_MJPEG,
                        mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v') : cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                        30, first.size());
  if (!video.isOpened()) {
    throw Error(path + ": cannot open " + (mp4 ? "an MPEG-4 (FFmpeg)" : "a Motion JPEG") + " video for writing");
  }
  try {
    video.write(first);
    for (int t = 1; t < in.tracks->num_frames; ++t) video.write(overlay_frame(in, t, width, height));
    video.release();
    std::error_code ec;
    fs::rename(tmp, final, ec);
    if (ec) throw Error(path + ": cannot write: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

}  // namespace armature::cli
