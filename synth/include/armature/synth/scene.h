// Articulated scenes for the simulator: what the bodies are, before anything moves.
//
// Units: pixels and radians in the image plane (x right, y down; a positive angle turns +x
// towards +y). A link is a box in its own frame: x from its hinge (x = 0) to `length`, y within
// ±width/2. The simulator maps pixels to Box2D metres by kPixelsPerMeter (simulate.h).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace armature::synth {

struct LinkSpec {
  std::string name;
  int parent = -1;                        // link index within its body; -1 for the body's root
  double length = 100;                    // px
  double width = 30;                      // px
  Eigen::Vector2d hinge_in_parent{0, 0};  // where the hinge sits in the parent's frame, px
  // Relative angle to the parent (for the root: the image angle at rest), rad, and the range the
  // joint's motor moves it through: [rest + lower, rest + upper], lower < upper (unused for the
  // root, whose turn is its body's turn_amplitude).
  double rest_angle = 0;
  double lower = -1.0, upper = 1.0;
};

struct BodySpec {
  std::string name;
  std::vector<LinkSpec> links;      // parents come before their children
  Eigen::Vector2d root_position;    // the root's hinge at rest, px
  double path_amplitude = 30;       // the root wanders this far (px) along a smooth path
  double turn_amplitude = 0.25;     // and turns this much (rad) around its rest angle
};

struct SceneSpec {
  std::string name;
  std::vector<BodySpec> bodies;
  int background_points = 0;        // points of a rigid, translating background
  double background_shift = 80;     // how far the background translates over the sequence, px
  int width = 640, height = 480;    // image size, px (points are not clipped to it)
};

// A scene parameter: name, default, range, meaning.
struct ParamSpec {
  std::string name;
  double value, min, max;
  std::string help;
  bool integer = false;
};

struct SceneInfo {
  std::string name;
  std::string help;
  std::vector<ParamSpec> params;
};

// The named scenes: chain, finger, human, two-objects, random.
const std::vector<SceneInfo>& scene_catalogue();

// Builds a named scene; `params` overrides defaults by name. Throws armature::Error on an
// unknown scene, an unknown parameter or a value out of its range. `seed` is used by the
// `random` scene for its tree and sizes.
SceneSpec make_scene(const std::string& name, const std::map<std::string, double>& params,
                     uint64_t seed);

}  // namespace armature::synth
