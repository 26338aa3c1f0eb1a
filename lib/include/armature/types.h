// Plain data shared by every stage of the pipeline.
//
// Units: lengths and coordinates in pixels of the image plane (x right, y down as stored in the
// input; the maths is the same either way), angles in radians, CCW positive in the (x, y)
// coordinate system of the data, time in frames (0-based).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace armature {

// Bad data or bad options: an error the caller can show (the command line prints it and exits
// non-zero). Broken invariants inside the library are assertions, not this.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Trajectories of N feature points over F frames, complete or with gaps (a tracker loses points
// and finds new ones).
struct Trajectories {
  int num_frames = 0;
  // External id of each point (as in the input file); the library works with indices 0..N-1.
  std::vector<int> point_ids;
  // Position of point i at frame t is p_image[i * num_frames + t]: each trajectory is
  // contiguous, which is how the stages read it (per edge, per part, over time).
  std::vector<Eigen::Vector2d> p_image;

  int num_points() const { return static_cast<int>(point_ids.size()); }
  const Eigen::Vector2d& at(int t, int i) const {
    return p_image[static_cast<size_t>(i) * num_frames + t];
  }
  Eigen::Vector2d& at(int t, int i) { return p_image[static_cast<size_t>(i) * num_frames + t]; }
  // The trajectory of point i: num_frames positions.
  const Eigen::Vector2d* track(int i) const { return p_image.data() + static_cast<size_t>(i) * num_frames; }

  // Whether point i is seen in frame t, laid out as p_image; empty when every point is seen in
  // every frame (then nothing is stored). An unseen position is NaN.
  std::vector<uint8_t> seen;
  bool complete() const { return seen.empty(); }
  bool visible(int t, int i) const { return seen.empty() || seen[static_cast<size_t>(i) * num_frames + t]; }
  // Frames in which point i is seen.
  int seen_frames(int i) const;

  // Builds trajectories from positions indexed [t][i]; point ids are 0..N-1.
  static Trajectories from_frames(const std::vector<std::vector<Eigen::Vector2d>>& p_frames);
};

// The tracks seen in every frame, ids kept, in input order; `dropped` (if given) gets the ids of
// the others.
Trajectories complete_tracks(const Trajectories& tracks, std::vector<int>* dropped = nullptr);
// The same without a copy of the complete tracks: they stay in `tracks`, moved down in its own
// storage, and the others move to `rest` (with their visibility), their ids to `dropped`.
void split_complete_tracks(Trajectories* tracks, Trajectories* rest, std::vector<int>* dropped);

// Throws Error unless the trajectories can be extracted from: at least 3 points, at least 2
// frames, finite coordinates where seen, unique ids, and no two points at the
// same position in frame 0 (among those seen there).
// `source` names the input in the message (a file name, or "trajectories").
void validate_trajectories(const Trajectories& tracks, const std::string& source);
// Its first part: at least 3 points, at least 2 frames, and N × F positions and visibility flags
// (what makes every position, frame 0's among them, safe to read).
void validate_layout(const Trajectories& tracks, const std::string& source);

// Seconds spent in each stage of extract(); `triangulate` includes checking the input, which runs
// beside it, `joints` is hypotheses and verification, which run fused pair by pair (find_joints
// in verify.h).
struct StageTimings {
  double triangulate = 0, filter = 0, orientation = 0, pyramid = 0, parts = 0, joints = 0,
         tree = 0, total = 0;
};

}  // namespace armature
