// Sequential RANSAC of planar rigid motions, the textbook competitor of motion segmentation. A
// hypothesis is the rigid motion, frame by frame, of two points drawn from those left; its
// inliers are the points within `threshold_scale` · s of it, RMS over the frames (on at most 128
// evenly spaced ones). The hypothesis with most inliers of `iterations` is refitted to them
// (least squares, fit_rigid_frames), its inliers become a group and leave the pool, and the next
// group is drawn from the rest. Told the number of groups, it draws that many and gives every
// point left the group whose motion fits it best; not told, it stops when the best hypothesis has
// fewer than `min_inliers` inliers and leaves the rest unassigned.
//
// The noise scale s comes from the data: the median over the points of the RMS residual of the
// rigid fit of each point with its `neighbours` nearest (frame 0), corrected for the fit's
// freedom as stage 5b's (motion.h); small neighbourhoods lie on one body nearly always.
#pragma once

#include "armature/types.h"

#include <cstdint>
#include <vector>

namespace armature {

struct RansacOptions {
  int iterations = 500;
  double threshold_scale = 4;  // multiples of s, as stage 5b's assign_scale
  int min_inliers = 5;
  int neighbours = 6;
  uint64_t seed = 1;
};

// Labels per point: 0.. in the order found, −1 for none. groups 0: not told. Throws Error when
// groups is negative or above the number of points.
std::vector<int> ransac_labels(const Trajectories& tracks, int groups, const RansacOptions& options = {});

}  // namespace armature
