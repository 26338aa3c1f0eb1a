// Scenes with analytic ground truth, for the tests and the benchmarks: planar chains of
// rectangular links joined by hinges, moved by closed-form joint angles, with feature points
// inside each link (a jittered grid, or uniform draws). Unlike the Box2D scenes, the truth here is
// exact to rounding, which is what a test of "joint within 1e-6 px" needs.
//
// Link j's hinge and angle at normalised time s = t / (F − 1):
//     angle_0(s) = root_turn · s,   angle_j = angle_{j−1} + swing · sin(2π (1 + frequency_step · j) s + j),
//     hinge_0(s) = origin + s · drift,   hinge_{j+1} = hinge_j + R(angle_j) (length, 0),
// and a point q of link j is at hinge_j + R(angle_j) q, plus Gaussian noise σ per coordinate.
#pragma once

#include "armature/parts.h"
#include "armature/types.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace armature::synth {

struct ChainSceneOptions {
  int links = 2;
  double length = 160;    // joint to joint, px
  double width = 40;      // px
  double clearance = 40;  // no point within this distance (along the link) of a joint, px
  double spacing = 12;    // grid step of the feature points, px
  int frames = 100;
  double swing = 1.0;                       // amplitude of each hinge's relative angle, rad
  double frequency_step = 0.5;              // hinge j swings 1 + frequency_step · j times
  Eigen::Vector2d origin{120, 240};         // root's proximal end at frame 0, px
  Eigen::Vector2d drift{60, 20};            // root translation over the sequence, px
  double root_turn = 0.5;                   // root rotation over the sequence, rad
  double sigma = 0;                         // Gaussian tracker noise per coordinate, px
  // 0: on each link a grid of step `spacing` jittered by a fifth of it (no four points
  // cocircular, so the triangulation is unique). Else this many points in all, point i on link
  // ⌊i · links / uniform_points⌋, drawn uniformly over it beyond `clearance` from either end.
  int uniform_points = 0;
  uint64_t seed = 1;
};

struct Scene {
  Trajectories tracks;
  std::vector<int> part_of_point;                          // true link of each point index
  std::vector<std::vector<Eigen::Vector2d>> joint_tracks;  // hinge j joins links j and j+1
  // Per link and frame: its proximal hinge and angle, px and rad.
  std::vector<std::vector<Eigen::Vector2d>> hinge;
  std::vector<Eigen::VectorXd> angle;
};

Scene make_chain(const ChainSceneOptions& options);
// The default options but for these.
ChainSceneOptions chain_options(int links, int frames = 100, double sigma = 0);

// Two unrelated rigid rectangles: one spinning about its centre, one translating.
Scene make_spinner_and_slider(int frames);

// The links of a chain as stage 5's parts, given directly: orientation = the link's angle,
// centroid = hinge + R(angle) (length / 2, offset).
std::vector<Part> chain_link_parts(const Scene& scene, double length, double offset);

}  // namespace armature::synth
