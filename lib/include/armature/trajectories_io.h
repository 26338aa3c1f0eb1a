// Trajectory files (DESIGN.md "Files"), behind one front: read_trajectories(path) picks the
// reader by the file's extension.
//
// Trajectories CSV (.csv): a header `frame,point,x,y`, then one row per observation; frame and
// point are integer ids ≥ 0, x and y pixels; rows in any order. F is the largest frame id + 1; a
// point without a row in some frame is not seen there (Trajectories::seen), which is no error,
// but a table of points × frames that the rows leave mostly empty (below 1/64 seen) is refused.
// Blank lines and CRLF line ends are accepted.
//
// Hopkins 155 (.mat; Tron & Vidal, CVPR 2007), the MATLAB files as shipped, read with matio:
// y (3 × P × F homogeneous pixel coordinates, divided by the third row here) and s (P motion-group
// labels, 1-based). Point ids are 0..P−1.
//
// Every reader throws Error naming the file, the line or variable, and what was expected.
#pragma once

#include "armature/types.h"

#include <string>
#include <string_view>
#include <vector>

namespace armature {

// The trajectories of a .csv or .mat file; `threads` (0: every core) parse a large CSV, the
// result and the error reported do not depend on it.
Trajectories read_trajectories(const std::string& path, int threads = 0);

// `source` names the text in messages (usually the file's path). Large texts are parsed by
// `threads` threads (0: every core); the result, and the error reported (the first in the
// file), do not depend on it.
Trajectories parse_trajectories_csv(std::string_view text, const std::string& source, int threads = 0);
Trajectories read_trajectories_csv(const std::string& path, int threads = 0);
std::string trajectories_to_csv(const Trajectories& tracks);
void write_trajectories_csv(const Trajectories& tracks, const std::string& path);

struct HopkinsMat {
  Trajectories tracks;
  std::vector<int> labels;  // per point, 0-based motion group
  int groups = 0;
};
// The most values (3 × points × frames for y) a .mat variable may hold: 1.2 GB of doubles.
constexpr double kMaxMatValues = 1.5e8;
// Little-endian MATLAB 5 files (-v6, -v7) only. Before matio reads the file, every variable's
// header is checked (a compressed one's inflated alone): a numeric or character array, its
// header within its element, a name of at most 63 bytes, at most kMaxMatValues values. Throws
// Error naming the file and the variable, or the byte where the container is malformed.
HopkinsMat read_hopkins_mat(const std::string& path);

}  // namespace armature
