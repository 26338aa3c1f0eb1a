// Stage 5 — rigid parts and their moving frames (paper Sec. 3 and 4.1).
//
// Each vertex of the pyramid's top level is a part. Its triangles are its receptive field; its
// frame at time t has the origin at the centroid m(t) of the part's triangle vertices and the
// x-axis at angle O_P(t), the part's orientation signal:
//     p_world = m(t) + R(O_P(t)) · p_part.
// (The paper's second reference point q = m + d·(cos O_P, sin O_P) fixes the same frame; d only
// scales it.)
//
// Parts of fewer than `min_triangles` triangles are dropped before labelling (beyond the paper,
// which keeps every part, min_triangles = 1): they are mostly triangles bridging a joint, with
// an orientation halfway between the two links'.
//
// Labels: a point that is a vertex of several parts' triangles goes to the part with the most
// triangles incident to it, ties to the lower part id. Points in no relevant triangle are
// unassigned. Every part keeps all of its triangle vertices for its frame, so a part whose
// vertices were all labelled to its neighbours still has a frame.
#pragma once

#include "armature/filter.h"
#include "armature/pyramid.h"
#include "armature/settings.h"
#include "armature/triangulate.h"
#include "armature/types.h"

#include <Eigen/Geometry>

#include <cmath>

#include <string>
#include <vector>

namespace armature {

struct PartsOptions {
  // The least number of triangles of a part; smaller top-level vertices are no parts. Paper: 1
  // (ExtractOptions::paper()). Range [1, 1000].
  int min_triangles = 4;

  std::string validate() const;
};

// min_triangles.
const SettingsTable<PartsOptions>& parts_settings();

struct Part {
  int object = -1;                 // the filter's object of its triangles
  std::vector<int> triangles;      // triangle ids, ascending
  std::vector<int> points;         // point indices labelled with this part, ascending
  std::vector<int> frame_points;   // every vertex of its triangles, ascending
  Eigen::VectorXd orientation;     // O_P(t), radians
  std::vector<Eigen::Vector2d> centroid;  // m(t), pixels

  // Whether the part has a frame at t. Parts found from tracks that are complete over only some
  // frames (extract.h) have none where fewer than 2 of their tracks are seen: O_P(t) and m(t)
  // are NaN there.
  bool posed(int t) const { return std::isfinite(orientation[t]); }
  // world_T_part at frame t.
  Eigen::Vector2d to_world(int t, const Eigen::Vector2d& p_part) const;
  Eigen::Vector2d to_part(int t, const Eigen::Vector2d& p_world) const;
};

struct PartsResult {
  std::vector<Part> parts;       // part id = index, in the order of the top-level vertices
  std::vector<int> part_of_point;  // per point index: part id, or -1
  std::vector<int> unassigned;   // point indices with no part, ascending
};

// The mean of the points' trajectories, per frame: a part's centroid m(t). `points` is not
// empty and ascending.
std::vector<Eigen::Vector2d> mean_track(const Trajectories& tracks, const std::vector<int>& points);

// with_frames = false leaves the centroids empty, for a caller that regroups the parts first
// (group_by_motion, which computes them for the parts it keeps).
PartsResult extract_parts(const Trajectories& tracks, const Triangulation& tri,
                          const FilterResult& filter, const Pyramid& pyramid,
                          const PartsOptions& options, int threads = 1, bool with_frames = true);

}  // namespace armature
