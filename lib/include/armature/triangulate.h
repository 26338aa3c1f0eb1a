// Stage 1 — triangulate (paper Sec. 3, "Detect points on different objects").
//
// A Delaunay triangulation T of the feature points' positions in the first frame, computed by
// OpenCV's cv::Subdiv2D. T gives every point a neighbourhood and produces the entities (edges,
// triangles) whose deformation and rotation the later stages measure.
//
// Subdiv2D triangulates inside a large virtual triangle; triangles touching its three virtual
// corners are dropped, which can leave out a few slivers along the convex hull.
#pragma once

#include "armature/types.h"

#include <array>
#include <vector>

namespace armature {

struct Triangulation {
  // Point-index triples, counter-clockwise in frame 0, sorted lexicographically after rotating
  // each triple so that its smallest index comes first.
  std::vector<std::array<int, 3>> triangles;
  // Unique edges as point-index pairs (lower index first), sorted.
  std::vector<std::array<int, 2>> edges;
  // triangle_edges[r] = the indices into `edges` of triangle r's three edges.
  std::vector<std::array<int, 3>> triangle_edges;
  // edge_triangles[e] = the one or two triangles that contain edge e (-1 where there is none).
  std::vector<std::array<int, 2>> edge_triangles;

  int num_triangles() const { return static_cast<int>(triangles.size()); }
  int num_edges() const { return static_cast<int>(edges.size()); }
};

// Triangulates p_frame0 (one position per point). Throws Error for fewer than 3 points, non-finite
// or duplicate positions, or points that are all collinear (no triangle exists).
Triangulation triangulate(const std::vector<Eigen::Vector2d>& p_frame0);

// The positions of frame 0 of `tracks`, the input of triangulate().
std::vector<Eigen::Vector2d> first_frame(const Trajectories& tracks);

}  // namespace armature
