// Stage 8 — minimum-μ spanning forest of the joints, rooted and directed.
#include "armature/tree.h"

#include "armature/disjoint_sets.h"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace armature {

const SettingsTable<TreeOptions>& tree_settings() {
  static const SettingsTable<TreeOptions> table = {
      member_setting("tree_joints", &TreeOptions::tree_joints, "", {},
                     "Report the kinematic tree's joints only; a valid joint that would close a "
                     "cycle is dropped (false: every valid joint, as the paper)"),
  };
  return table;
}

std::string TreeOptions::validate() const { return validate_settings(tree_settings(), *this); }

KinematicTree kinematic_tree(const std::vector<Part>& parts, const std::vector<Joint>& joints) {
  const int num_parts = static_cast<int>(parts.size());
  std::vector<int> order(joints.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    const Joint& a = joints[x];
    const Joint& b = joints[y];
    return std::tie(a.inaccuracy, a.part_a, a.part_b) < std::tie(b.inaccuracy, b.part_a, b.part_b);
  });
  DisjointSets forest(num_parts);
  // adjacent[p] = (neighbour, joint index), kept in ascending neighbour order.
  std::vector<std::vector<std::pair<int, int>>> adjacent(num_parts);
  for (int j : order) {
    if (!forest.unite(joints[j].part_a, joints[j].part_b)) continue;
    adjacent[joints[j].part_a].push_back({joints[j].part_b, j});
    adjacent[joints[j].part_b].push_back({joints[j].part_a, j});
  }
  for (auto& a : adjacent) std::sort(a.begin(), a.end());

  // Root of each tree: its part with the most triangles, ties to the lower id.
  std::vector<int> root_of(num_parts, -1);
  for (int p = 0; p < num_parts; ++p) {
    int& root = root_of[forest.find(p)];
    if (root < 0 || parts[p].triangles.size() > parts[root].triangles.size()) root = p;
  }
  KinematicTree tree;
  std::vector<bool> seen(num_parts, false);
  for (int p = 0; p < num_parts; ++p) {
    const int root = root_of[p];
    if (root < 0) continue;
    tree.roots.push_back(root);
    seen[root] = true;
    std::vector<int> queue = {root};
    for (size_t head = 0; head < queue.size(); ++head) {
      for (const auto& [to, j] : adjacent[queue[head]]) {
        if (seen[to]) continue;
        seen[to] = true;
        tree.edges.push_back({queue[head], to});
        tree.joint_of_edge.push_back(j);
        queue.push_back(to);
      }
    }
  }
  return tree;
}

}  // namespace armature
