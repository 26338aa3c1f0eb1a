// Box2D simulation of a scene's articulated bodies (Box2D 2.4, Debian libbox2d-dev).
//
// Each link is a dynamic Box2D body with one box fixture (no collisions: the bodies move in the
// image plane, where projections overlap freely), its origin at the link's hinge. A revolute
// joint with a motor joins it to its parent; the body's root is a kinematic body moved along a
// smooth path. Gravity is zero. Each video frame is `substeps` fixed Box2D steps.
//
// Motion, drawn from the seed, smooth in normalised time s = t / (F − 1):
//   root:   p(s) = p_rest + A (sin(2π d₁ s + ψ₁) − sin ψ₁, sin(2π d₂ s + ψ₂) − sin ψ₂),
//           θ(s) = θ_rest + B sin(2π d₃ s + ψ₃),                       d ∈ [0.5, 1.5]
//   joint:  q*(s) = rest + mid + 0.9 half (sin(2π c₁ s + φ₁) + a sin(2π c₂ s + φ₂)) / (1 + a),
//           mid, half the centre and half-width of [lower, upper], c₁ ∈ [1, 2], c₂ ∈ [2, 4],
//           a ∈ [0, 0.5]; the motor's speed each step is the one that reaches q* at the step's end.
// So every joint sweeps at least 1.8 half-widths of its range in every sequence. `amplitude`
// multiplies half (and the joint's limits about mid).
//
// Ground truth comes from Box2D itself: link poses from the bodies, joint positions as the
// midpoint of the revolute joint's two anchors, and the joint's constraint error as the
// distance between those anchors.
#pragma once

#include "armature/synth/scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace armature::synth {

// Pixels per Box2D metre. Box2D stops correcting a joint once its error is below its linear
// slop of 0.005 m; at 5 px/m that is 0.025 px. Links of 20–300 px are 4–60 m bodies.
constexpr double kPixelsPerMeter = 5.0;
constexpr double kFramesPerSecond = 30.0;

struct SimulationOptions {
  int frames = 300;               // video frames, ≥ 2
  int substeps = 8;               // Box2D steps per frame, [1, 100]
  // Scales every joint's motion about the centre of its range (range and limits alike), so
  // that sweeps can ask how small an articulation the method still sees; the root's path is
  // unchanged. [0.05, 4].
  double amplitude = 1;
  int velocity_iterations = 30;   // Box2D solver iterations per step
  int position_iterations = 20;
  uint64_t seed = 0;
};

struct LinkPose {
  Eigen::Vector2d hinge;  // the link frame's origin in the image, px
  double angle = 0;       // the link's x-axis in the image, rad (continuous, not wrapped)
};

struct JointTrack {
  int parent = 0, child = 0;             // global link ids (links of all bodies, in order)
  std::vector<Eigen::Vector2d> track;    // px, per frame
  std::vector<double> relative_angle;    // child angle − parent angle, rad, per frame
  double constraint_error = 0;           // max over frames of the anchors' distance, px
};

struct Simulation {
  std::vector<std::vector<LinkPose>> poses;  // [frame][global link id]
  std::vector<JointTrack> joints;            // one per non-root link, in link order
  double max_constraint_error = 0;           // px
};

Simulation simulate(const SceneSpec& scene, const SimulationOptions& options);

}  // namespace armature::synth
