// Stage 8 — the kinematic model (paper Sec. 5, "As in [20], a kinematic model (tree) ...").
//
// The minimum-μ spanning forest of the valid joints (Kruskal; ties by the pair's ids): among
// joints that would close a cycle the less accurate one is dropped. Each tree is rooted at its
// part with the most triangles (ties: the lower id) and its edges point from parent to child.
#pragma once

#include "armature/parts.h"
#include "armature/settings.h"
#include "armature/verify.h"

#include <array>
#include <vector>

namespace armature {

struct KinematicTree {
  std::vector<std::array<int, 2>> edges;  // [parent, child], breadth-first from each root
  std::vector<int> joint_of_edge;         // index into the joints given
  std::vector<int> roots;                 // one per tree (a part without joints is its own)
};

struct TreeOptions {
  // The model is a tree: its joints are the tree's edges, and a valid joint that would close a
  // cycle is dropped (false: every valid joint is reported, as the paper's Sec. 4.2 selects
  // them; the tree is the same).
  bool tree_joints = true;

  std::string validate() const;
};

// tree_joints.
const SettingsTable<TreeOptions>& tree_settings();

KinematicTree kinematic_tree(const std::vector<Part>& parts, const std::vector<Joint>& joints);

}  // namespace armature
