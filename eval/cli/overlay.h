// Pictures of a result: one frame of the trajectories with the model (parts in colours, their
// triangles, joints as crosses, the tree as lines from part centroids through their joints) and,
// if given, the true joints as small green rings.
#pragma once

#include "armature/extract.h"
#include "armature/types.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace armature::cli {

struct OverlayInput {
  const Trajectories* tracks = nullptr;
  const Model* model = nullptr;                                // optional
  std::vector<std::vector<Eigen::Vector2d>> true_joint_tracks;  // optional, per joint per frame
};

// Renders the given frames side by side (each image_width × image_height px, coordinates as in
// the data) and writes a PNG. Throws Error if a frame is out of range or the file can't be
// written.
void write_overlay_png(const OverlayInput& input, const std::vector<int>& frames, int image_width,
                       int image_height, const std::string& path);

}  // namespace armature::cli
