// Pictures of a result: one frame of the trajectories with the model (parts in colours, their
// triangles, joints as crosses, the tree as lines from part centroids through their joints) and,
// if given, the true joints as small green rings.
#pragma once

#include "armature/extract.h"
#include "armature/types.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <functional>

#include <optional>
#include <string>
#include <vector>

namespace armature::cli {

struct OverlayInput {
  const Trajectories* tracks = nullptr;
  const Model* model = nullptr;                                // optional
  // The model's triangulation (point ids), each edge relevant (its length varies by less than
  // the filter's threshold) or separating; optional, drawn under the parts.
  struct Edge {
    int a, b;
    bool relevant;
  };
  std::vector<Edge> edges;
  std::vector<std::vector<Eigen::Vector2d>> true_joint_tracks;  // optional, per joint per frame
  // The video frame t to draw over (8-bit BGR, the data's pixels), when there is a video.
  std::function<cv::Mat(int t)> frame_image;
  int image_width = 640, image_height = 480;  // the data's image, px, when there is no video frame
};

// Draws the given frames side by side and writes a picture of the given format (png, jpg, jpeg,
// bmp, tif, tiff; empty: the path's extension, png for "-", standard output). Each is width ×
// height px (0: the image's size), the image (the video frame, or image_width × image_height)
// scaled to it. Points not seen in a frame are not drawn there. Throws Error if the type is
// unknown, a frame is out of range or the file can't be written.
void write_overlay_picture(const OverlayInput& input, const std::vector<int>& frames, int width, int height,
                           const std::string& path, const std::string& format = "");
// Whether a video path is MPEG-4 (.mp4) rather than Motion JPEG (.avi); throws Error, naming
// the path, for any other type.
bool video_is_mp4(const std::string& path);
// Every frame so drawn, as a video of the path's type (video_is_mp4) at 30 fps, written to a
// temporary beside it first.
void write_overlay_video(const OverlayInput& input, int width, int height, const std::string& path);

}  // namespace armature::cli
