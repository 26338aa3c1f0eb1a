// The triangle baseline's joints.
#include "armature/baseline_joints.h"

#include <algorithm>
#include <set>
#include <tuple>

namespace armature {

std::vector<Joint> triangle_joints(const Trajectories& tracks, const Triangulation& tri, const FilterResult& filter,
                                   const std::vector<Part>& parts, const std::vector<int>& part_of_point) {
  std::set<std::tuple<int, int, int>> found;  // (part_a, part_b, vertex)
  for (int r = 0; r < tri.num_triangles(); ++r) {
    const auto& t = tri.triangles[r];
    // Edge k of the triangle joins t[k] and t[(k + 1) % 3]; it is rigid when Δ is below threshold.
    std::array<bool, 3> rigid{};
    for (int k = 0; k < 3; ++k) {
      const int a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
      for (int e : tri.triangle_edges[r]) {
        if (tri.edges[e][0] == a && tri.edges[e][1] == b) rigid[k] = filter.length_variation[e] < filter.threshold;
      }
    }
    if (rigid[0] + rigid[1] + rigid[2] != 2) continue;
    const int deforming = !rigid[0] ? 0 : !rigid[1] ? 1 : 2;
    // The deforming edge joins u and w; the apex is the vertex opposite it.
    const int u = t[deforming], w = t[(deforming + 1) % 3], apex = t[(deforming + 2) % 3];
    const int pu = part_of_point[u], pw = part_of_point[w];
    if (pu < 0 || pw < 0 || pu == pw) continue;
    found.insert({std::min(pu, pw), std::max(pu, pw), apex});
  }
  std::vector<Joint> joints;
  for (const auto& [a, b, apex] : found) {
    Joint j;
    j.part_a = a;
    j.part_b = b;
    const Eigen::Vector2d at0 = tracks.at(0, apex);
    j.c_part_a = parts[a].to_part(0, at0);
    j.c_part_b = parts[b].to_part(0, at0);
    j.inaccuracy = joint_track(parts[a], parts[b], j.c_part_a, j.c_part_b, nullptr);
    j.track.resize(tracks.num_frames);
    for (int f = 0; f < tracks.num_frames; ++f) j.track[f] = tracks.at(f, apex);
    joints.push_back(std::move(j));
  }
  return joints;
}

}  // namespace armature
