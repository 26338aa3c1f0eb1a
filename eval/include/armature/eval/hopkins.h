// Hopkins 155 (Tron & Vidal, CVPR 2007): real trajectories with a motion-group label per point,
// read from the MATLAB files as shipped (Debian libmatio-dev).
//
// Each sequence DIR/<name>/<name>_truth.mat holds y (3 × P × F homogeneous pixel coordinates;
// divided by the third row here) and s (P group labels, 1-based). The labels are motion groups,
// not joints: Hopkins has no joint ground truth.
#pragma once

#include "armature/types.h"

#include <string>
#include <vector>

namespace armature::eval {

struct HopkinsSequence {
  std::string name;
  Trajectories tracks;
  std::vector<int> labels;  // per point, 0-based group
  int groups = 0;
};

// Throws Error naming the file and the variable on a missing or malformed variable.
HopkinsSequence read_hopkins_mat(const std::string& path, const std::string& name);

// The sequences below `dir` (sub-directories holding <name>_truth.mat), by name.
std::vector<HopkinsSequence> read_hopkins_dir(const std::string& dir);

}  // namespace armature::eval
