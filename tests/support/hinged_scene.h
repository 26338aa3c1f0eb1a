// Scenes with analytic ground truth for the tests: planar chains of rectangular links joined by
// hinges, moved by closed-form joint angles, with feature points on a jittered grid inside each
// link. Unlike the Box2D scenes of synth/, the truth here is exact to rounding, which is what a
// test of "joint within 1e-6 px" needs.
#pragma once

#include "armature/types.h"

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace armature::testing {

struct ChainSceneOptions {
  int links = 2;
  double length = 160;    // joint to joint, px
  double width = 40;      // px
  double clearance = 40;  // no point within this distance (along the link) of a joint, px
  double spacing = 12;    // grid step of the feature points, px
  int frames = 100;
  double swing = 1.0;                       // amplitude of each hinge's relative angle, rad
  Eigen::Vector2d origin{120, 240};         // root's proximal end at frame 0, px
  Eigen::Vector2d drift{60, 20};            // root translation over the sequence, px
  double root_turn = 0.5;                   // root rotation over the sequence, rad
  double sigma = 0;                         // Gaussian tracker noise per coordinate, px
  uint32_t seed = 1;
};

struct Scene {
  Trajectories tracks;
  std::vector<int> part_of_point;                          // true link of each point index
  std::vector<std::vector<Eigen::Vector2d>> joint_tracks;  // hinge j joins links j and j+1
};

Scene make_chain(const ChainSceneOptions& options);

// Two unrelated rigid rectangles: one spinning about its centre, one translating.
Scene make_spinner_and_slider(int frames);

// Uniform and normal draws built on std::mt19937's output, which the standard fixes; the
// standard distributions are not, so they could differ between standard libraries.
class PortableRandom {
 public:
  explicit PortableRandom(uint32_t seed) : engine_(seed) {}
  double uniform();  // [0, 1)
  double normal();   // mean 0, standard deviation 1 (Box–Muller)

 private:
  std::mt19937 engine_;
};

}  // namespace armature::testing
