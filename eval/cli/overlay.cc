// Overlay rendering with OpenCV.
#include "overlay.h"

#include "armature/json.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

cv::Point px(const Eigen::Vector2d& p) {
  return cv::Point(static_cast<int>(std::lround(p.x() * 4)), static_cast<int>(std::lround(p.y() * 4)));
}

void draw_frame(cv::Mat& img, const OverlayInput& in, int t) {
  const Trajectories& tracks = *in.tracks;
  const int shift = 2;  // sub-pixel drawing: coordinates carry 2 fractional bits
  std::map<int, int> index_of;
  for (int i = 0; i < tracks.num_points(); ++i) index_of[tracks.point_ids[i]] = i;
  std::vector<int> part_of(tracks.num_points(), -1);
  if (in.model) {
    for (const ModelPart& part : in.model->parts) {
      const cv::Scalar colour = part_colour(part.id) * 0.55;
      for (const auto& tri : part.triangles) {
        for (int k = 0; k < 3; ++k) {
          cv::line(img, px(tracks.at(t, index_of.at(tri[k]))), px(tracks.at(t, index_of.at(tri[(k + 1) % 3]))),
                   colour, 1, cv::LINE_AA, shift);
        }
      }
      for (int id : part.points) part_of[index_of.at(id)] = part.id;
    }
  }
  for (int i = 0; i < tracks.num_points(); ++i) {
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

void write_overlay_png(const OverlayInput& in, const std::vector<int>& frames, int width, int height,
                       const std::string& path) {
  if (frames.empty()) throw Error("overlay: no frame to draw");
  std::vector<cv::Mat> tiles;
  for (int t : frames) {
    if (t < 0 || t >= in.tracks->num_frames) {
      throw Error("overlay: frame " + std::to_string(t) + " is outside 0.." +
                  std::to_string(in.tracks->num_frames - 1));
    }
    cv::Mat img(height, width, CV_8UC3, cv::Scalar(30, 30, 30));
    draw_frame(img, in, t);
    tiles.push_back(img);
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  std::vector<uchar> png;
  if (!cv::imencode(".png", strip, png)) throw Error(path + ": PNG encoding failed");
  write_text_file_atomic(path, std::string(png.begin(), png.end()));
}

}  // namespace armature::cli
