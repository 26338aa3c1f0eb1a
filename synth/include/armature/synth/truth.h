// Ground truth of a synthesised sequence, and its JSON file (DESIGN.md "Truth JSON").
//
//   scene, seed, frames, fps, pixels_per_meter, image [w, h], settings {scene parameters, noise},
//   points[{id, kind, part, object}]       kind: link | background | sliding | outlier
//   parts[{id, object, parent, name, length, width, background, pose}]
//       pose: [[x, y, angle] per frame], the link frame's origin (its hinge, px) and x-axis
//       (rad) in the image; for the background its translation since frame 0 and 0
//   joints[{parts:[parent, child], track:[[x,y] per frame], constraint_error}]
//   tree[[parent, child]], max_constraint_error   (px; Box2D's joint anchor distance)
// Read back, only points[{id, part}] is required (a user's own labelled tracks); see
// parse_truth_json.
#pragma once

#include "armature/synth/features.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace armature::synth {

struct TruthPoint {
  int id = 0;
  PointKind kind = PointKind::kLink;
  int part = -1, object = -1;
};

struct TruthPart {
  int id = 0, object = 0, parent = -1;
  std::string name;
  double length = 0, width = 0;  // px; 0 for the background
  bool background = false;
  std::vector<Eigen::Vector3d> pose;  // per frame, as above; empty when not known
};

struct TruthJoint {
  std::array<int, 2> parts{};           // [parent, child]
  std::vector<Eigen::Vector2d> track;   // px, per frame
  double constraint_error = 0;          // px
};

struct Truth {
  std::string scene;
  uint64_t seed = 0;
  int frames = 0;
  int width = 640, height = 480;
  nlohmann::ordered_json settings;  // scene parameters and noise, as given
  std::vector<TruthPoint> points;
  std::vector<TruthPart> parts;
  std::vector<TruthJoint> joints;
  // False when the truth says nothing of joints (a user's point labels, a Hopkins sequence):
  // the joint and tree metrics are then not scored (NaN), rather than every found joint wrong.
  bool joints_given = true;
  double max_constraint_error = 0;
};

nlohmann::ordered_json truth_to_json(const Truth& truth);
// Throws Error naming `source` and the offending field.
Truth parse_truth_json(const std::string& text, const std::string& source);
Truth read_truth_json(const std::string& path);

}  // namespace armature::synth
