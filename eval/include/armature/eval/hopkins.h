// The Hopkins 155 benchmark (Tron & Vidal, CVPR 2007) as a folder: DIR/<name>/<name>_truth.mat
// per sequence, each read by read_hopkins_mat() (armature/trajectories_io.h). The labels are
// motion groups, not joints: Hopkins has no joint ground truth.
#pragma once

#include "armature/synth/truth.h"
#include "armature/trajectories_io.h"

#include <string>
#include <vector>

namespace armature::eval {

struct HopkinsSequence {
  std::string name;
  Trajectories tracks;
  std::vector<int> labels;  // per point, 0-based group
  int groups = 0;
};

// A Hopkins sequence's labels as a truth to score against: each motion group is a part and an
// object of its own, every point a link point of its group; no joints (Hopkins has none).
synth::Truth hopkins_truth(const HopkinsMat& mat, const std::string& name);
// The truth of a file: a .mat is read as Hopkins 155, anything else as the truth JSON of synth.
synth::Truth read_truth(const std::string& path);

// The sequences below `dir` (sub-directories holding <name>_truth.mat), by name.
std::vector<HopkinsSequence> read_hopkins_dir(const std::string& dir);

// The benchmark's category of a sequence, from its name (a _gNN suffix, the two-group
// subsequences of a three-group one, ignored): "articulated" (arm, articulated, dancing, head,
// kanatani3, people1, people2, two_cranes), "traffic" (cars*, truck*, kanatani1, kanatani2) or
// "checkerboard" (the rest: 1R2RC, 2T3RCR, ...).
std::string hopkins_category(const std::string& name);

}  // namespace armature::eval
