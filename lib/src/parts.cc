// Stage 5 — parts from the pyramid's top level: point labels, centroids, frames.
#include "armature/parts.h"

#include "kernels/simd.h"

#include <algorithm>
#include <cassert>

namespace armature {

Eigen::Vector2d Part::to_world(int t, const Eigen::Vector2d& p_part) const {
  return centroid[t] + Eigen::Rotation2Dd(orientation[t]) * p_part;
}

Eigen::Vector2d Part::to_part(int t, const Eigen::Vector2d& p_world) const {
  return Eigen::Rotation2Dd(-orientation[t]) * (p_world - centroid[t]);
}

// One trajectory after another (the storage order), summed in point order.
std::vector<Eigen::Vector2d> mean_track(const Trajectories& tracks, const std::vector<int>& points) {
  std::vector<Eigen::Vector2d> mean(tracks.num_frames);
  double* sum = mean.data()->data();  // (x, y) per frame, as a track
  for (int i : points) {
    simd::mean_term(i == points.front(), i == points.back(), 1.0, tracks.track(i)->data(),
                    static_cast<double>(points.size()), 2 * tracks.num_frames, sum);
  }
  return mean;
}

const SettingsTable<PartsOptions>& parts_settings() {
  static const SettingsTable<PartsOptions> table = {
      member_setting("min_triangles", &PartsOptions::min_triangles, "triangles", {1, 1000},
                     "Least triangles of a part; smaller groups are dropped (paper: 1)"),
  };
  return table;
}

std::string PartsOptions::validate() const { return validate_settings(parts_settings(), *this); }

PartsResult extract_parts(const Trajectories& tracks, const Triangulation& tri,
                          const FilterResult& filter, const Pyramid& pyramid,
                          const PartsOptions& options, int threads, bool with_frames) {
  const int n = tracks.num_points();
  std::vector<int> top;  // the top-level vertices that are parts
  for (int v = 0; v < static_cast<int>(pyramid.top().vertices.size()); ++v) {
    if (pyramid.top().vertices[v].size() >= options.min_triangles) top.push_back(v);
  }
  PartsResult out;
  out.parts.resize(top.size());

  // incident[i] lists (part, triangles of that part at point i), gathered in part order.
  std::vector<std::vector<std::pair<int, int>>> incident(n);
  for (size_t id = 0; id < top.size(); ++id) {
    Part& part = out.parts[id];
    part.triangles = pyramid.top().vertices[top[id]].receptive_field;
    part.orientation = pyramid.top().signal(top[id]);
    part.object = filter.object[part.triangles.front()];
    for (int r : part.triangles) {
      assert(filter.object[r] == part.object);
      for (int i : tri.triangles[r]) {
        part.frame_points.push_back(i);
        auto& at = incident[i];
        if (at.empty() || at.back().first != static_cast<int>(id)) at.push_back({id, 0});
        ++at.back().second;
      }
    }
    std::sort(part.frame_points.begin(), part.frame_points.end());
    part.frame_points.erase(std::unique(part.frame_points.begin(), part.frame_points.end()),
                            part.frame_points.end());
  }
  const int num_parts = static_cast<int>(out.parts.size());
  if (with_frames) {
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int id = 0; id < num_parts; ++id) out.parts[id].centroid = mean_track(tracks, out.parts[id].frame_points);
  }

  out.part_of_point.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    if (incident[i].empty()) {
      out.unassigned.push_back(i);
      continue;
    }
    // max_element keeps the first of equal counts: the lower part id.
    const auto best = std::max_element(incident[i].begin(), incident[i].end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    out.part_of_point[i] = best->first;
    out.parts[best->first].points.push_back(i);
  }
  return out;
}

}  // namespace armature
