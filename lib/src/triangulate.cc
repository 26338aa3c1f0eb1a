// Stage 1 — Delaunay triangulation of frame 0 with cv::Subdiv2D.
#include "armature/triangulate.h"

#include "buckets.h"
#include "kernels/spatial_order.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <sstream>
#include <tuple>

namespace armature {
namespace {

// Subdiv2D numbers its dummy vertex 0 and the virtual outer triangle's corners 1..3.
constexpr int kFirstRealVertex = 4;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

}  // namespace

std::vector<Eigen::Vector2d> first_frame(const Trajectories& tracks) {
  std::vector<Eigen::Vector2d> out(tracks.num_points());
  for (int i = 0; i < tracks.num_points(); ++i) out[i] = tracks.at(0, i);
  return out;
}

Triangulation triangulate(const std::vector<Eigen::Vector2d>& p_frame0) {
  const int n = static_cast<int>(p_frame0.size());
  if (n < 3) {
    throw Error("triangulate: need at least 3 points to form a triangle, got " + std::to_string(n));
  }
  Eigen::Vector2d lo = p_frame0[0], hi = p_frame0[0];
  for (int i = 0; i < n; ++i) {
    if (!p_frame0[i].allFinite()) {
      throw Error("triangulate: point index " + std::to_string(i) + " has a non-finite position");
    }
    lo = lo.cwiseMin(p_frame0[i]);
    hi = hi.cwiseMax(p_frame0[i]);
  }
  // Subdiv2D works in float inside an integer rectangle that must strictly contain every point.
  const double max_abs = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  if (max_abs > 1e7) {
    throw Error("triangulate: coordinates up to " + std::to_string(max_abs) +
                " px are out of range (at most 1e7 px)");
  }
  const int x0 = static_cast<int>(std::floor(lo.x())) - 1;
  const int y0 = static_cast<int>(std::floor(lo.y())) - 1;
  const int x1 = static_cast<int>(std::ceil(hi.x())) + 2;
  const int y1 = static_cast<int>(std::ceil(hi.y())) + 2;
  cv::Subdiv2D subdiv(cv::Rect(x0, y0, x1 - x0, y1 - y0));

  // Inserted in Morton order: Subdiv2D locates each new point by walking from the previous one,
  // a short walk when they are neighbours. The Delaunay triangulation does not depend on it.
  std::vector<int> point_of_vertex;  // Subdiv2D vertex id -> point index
  for (int i : spatial_order(p_frame0)) {
    const int vertex = subdiv.insert(cv::Point2f(static_cast<float>(p_frame0[i].x()),
                                                 static_cast<float>(p_frame0[i].y())));
    if (vertex < static_cast<int>(point_of_vertex.size()) + kFirstRealVertex) {
      const int other = point_of_vertex.at(vertex - kFirstRealVertex);
      std::ostringstream msg;
      msg << "triangulate: points index " << std::min(other, i) << " and " << std::max(other, i)
          << " coincide in frame 0 (at (" << p_frame0[i].x() << ", " << p_frame0[i].y()
          << ")); every point needs its own position";
      throw Error(msg.str());
    }
    point_of_vertex.push_back(i);
  }

  // A walk around the left face of a directed edge closes after three steps on a triangle, which
  // is taken only from the lowest-numbered of the three edges. Some triangles are still met twice
  // (a third of them, on 1000 random points), and the copies go after the sort.
  std::vector<int> leading_edges;
  subdiv.getLeadingEdgeList(leading_edges);
  std::vector<std::array<int, 3>> triangles;
  triangles.reserve(2 * n);
  for (int leading : leading_edges) {
    for (int e1 : {leading, leading ^ 2}) {  // both directions of the quad-edge
      const int e2 = subdiv.getEdge(e1, cv::Subdiv2D::NEXT_AROUND_LEFT);
      const int e3 = subdiv.getEdge(e2, cv::Subdiv2D::NEXT_AROUND_LEFT);
      if (e1 > e2 || e1 > e3 || subdiv.getEdge(e3, cv::Subdiv2D::NEXT_AROUND_LEFT) != e1) continue;
      std::array<int, 3> v = {subdiv.edgeOrg(e1), subdiv.edgeOrg(e2), subdiv.edgeOrg(e3)};
      if (*std::min_element(v.begin(), v.end()) < kFirstRealVertex) continue;
      for (int& id : v) id = point_of_vertex[id - kFirstRealVertex];
      const double area2 = cross(p_frame0[v[0]], p_frame0[v[1]], p_frame0[v[2]]);
      if (area2 == 0) continue;
      if (area2 < 0) std::swap(v[1], v[2]);
      std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
      triangles.push_back(v);
    }
  }
  std::sort(triangles.begin(), triangles.end());
  triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
  if (triangles.empty()) {
    throw Error("triangulate: the " + std::to_string(n) +
                " points of frame 0 are collinear; no triangle can be formed");
  }

  Triangulation tri;
  tri.triangles = std::move(triangles);
  // The triangle sides as (lower point, higher point), in that order by a counting sort on the
  // lower point and a sort of each point's few higher ones; equal pairs are one edge, numbered in
  // order.
  struct Side {
    int high, triangle, k;
  };
  // Side k of triangle r is item 3r + k, from corner k to corner k + 1.
  const Buckets by_low = counting_sort(n, [&tri](auto put) {
    for (int r = 0; r < tri.num_triangles(); ++r) {
      const auto& t = tri.triangles[r];
      for (int k = 0; k < 3; ++k) put(std::min(t[k], t[(k + 1) % 3]), 3 * r + k);
    }
  });
  std::vector<Side> sides;
  sides.reserve(by_low.items.size());
  for (int item : by_low.items) {
    const auto& t = tri.triangles[item / 3];
    const int k = item % 3;
    sides.push_back({std::max(t[k], t[(k + 1) % 3]), item / 3, k});
  }
  tri.triangle_edges.resize(tri.triangles.size());
  for (int low = 0; low < n; ++low) {
    const auto first = sides.begin() + by_low.first[low], last = sides.begin() + by_low.first[low + 1];
    // By the higher point, then by triangle and side.
    std::sort(first, last, [](const Side& x, const Side& y) {
      return std::tie(x.high, x.triangle, x.k) < std::tie(y.high, y.triangle, y.k);
    });
    for (auto it = first; it != last; ++it) {
      if (it == first || it->high != (it - 1)->high) {
        tri.edges.push_back({low, it->high});
        tri.edge_triangles.push_back({it->triangle, -1});
      } else {
        // Delaunay triangles meet edge to edge: an edge has at most two triangles.
        tri.edge_triangles.back()[1] = it->triangle;
      }
      tri.triangle_edges[it->triangle][it->k] = tri.num_edges() - 1;
    }
  }
  return tri;
}

}  // namespace armature
