// Overlay rendering with OpenCV.
#include "overlay.h"

#include "armature/json.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <map>

namespace armature::cli {
namespace {

cv::Scalar part_colour(int part) {
  // Well-separated hues from the golden angle, in BGR.
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((part * 47) % 180, 200, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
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
  if (in.model) {
    for (const ModelPart& part : in.model->parts) {
      const cv::Scalar colour = part_colour(part.id) * 0.55;
      for (const auto& tri : part.triangles) {
        const bool seen = tracks.visible(t, index_of.at(tri[0])) && tracks.visible(t, index_of.at(tri[1])) &&
                          tracks.visible(t, index_of.at(tri[2]));
        for (int k = 0; k < 3 && seen; ++k) {
          cv::line(img, px(tracks.at(t, index_of.at(tri[k]))), px(tracks.at(t, index_of.at(tri[(k + 1) % 3]))),
                   colour, 1, cv::LINE_AA, shift);
        }
      }
      for (int id : part.points) part_of[index_of.at(id)] = part.id;
    }
  }
  for (int i = 0; i < tracks.num_points(); ++i) {
    if (!tracks.visible(t, i)) continue;
    const cv::Scalar colour = part_of[i] < 0 ? cv::Scalar(140, 140, 140) : part_colour(part_of[i]);
    cv::circle(img, px(tracks.at(t, i)), 3 * 4, colour, cv::FILLED, cv::LINE_AA, shift);
  }
  for (const auto& truth : in.true_joint_tracks) {
    cv::circle(img, px(truth.at(t)), 7 * 4, cv::Scalar(60, 220, 60), 2, cv::LINE_AA, shift);
  }
  if (in.model) {
    for (const ModelJoint& j : in.model->joints) {
      const cv::Point c = px(j.track.at(t));
      const int r = 9 * 4;
      cv::line(img, c - cv::Point(r, r), c + cv::Point(r, r), cv::Scalar(255, 255, 255), 2, cv::LINE_AA, shift);
      cv::line(img, c - cv::Point(r, -r), c + cv::Point(r, -r), cv::Scalar(255, 255, 255), 2, cv::LINE_AA, shift);
    }
  }
  cv::putText(img, "frame " + std::to_string(t), cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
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

void write_overlay_png(const OverlayInput& in, const std::vector<int>& frames, int width, int height,
                       const std::string& path) {
  if (frames.empty()) throw Error("overlay: no frame to draw");
  std::vector<cv::Mat> tiles;
  for (int t : frames) tiles.push_back(overlay_frame(in, t, width, height));
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  std::vector<uchar> png;
  if (!cv::imencode(".png", strip, png)) throw Error(path + ": PNG encoding failed");
  write_text_file_atomic(path, std::string(png.begin(), png.end()));
}

void write_overlay_video(const OverlayInput& in, int width, int height, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path final(path);
  const fs::path tmp = final.parent_path() / (".tmp." + final.filename().string());
  const cv::Mat first = overlay_frame(in, 0, width, height);
  cv::VideoWriter video(tmp.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                        first.size());
  if (!video.isOpened()) throw Error(path + ": cannot open a Motion JPEG video for writing");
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
