// The scene catalogue.
#include "armature/synth/scene.h"

#include "armature/synth/random.h"
#include "armature/types.h"

#include <cmath>
#include <sstream>

namespace armature::synth {
namespace {

constexpr double kUp = -M_PI / 2;  // image angle of "up" (y grows downwards)

LinkSpec link(const std::string& name, int parent, double length, double width,
              Eigen::Vector2d hinge, double rest, double lower, double upper) {
  LinkSpec l;
  l.name = name;
  l.parent = parent;
  l.length = length;
  l.width = width;
  l.hinge_in_parent = hinge;
  l.rest_angle = rest;
  l.lower = lower;
  l.upper = upper;
  return l;
}

BodySpec chain_body(const std::string& name, int links, double length, double width,
                    Eigen::Vector2d root) {
  BodySpec body;
  body.name = name;
  body.root_position = root;
  for (int j = 0; j < links; ++j) {
    body.links.push_back(link(name + ".link" + std::to_string(j), j - 1, length, width,
                              Eigen::Vector2d(j == 0 ? 0.0 : length, 0), 0.0, -1.0, 1.0));
  }
  return body;
}

SceneSpec chain(const std::map<std::string, double>& p, uint64_t) {
  const int k = static_cast<int>(p.at("links"));
  const double length = p.at("length");
  SceneSpec s;
  s.name = "chain";
  s.bodies.push_back(chain_body("chain", k, length, p.at("width"),
                                Eigen::Vector2d(320 - 0.5 * k * length, 240)));
  return s;
}

SceneSpec finger(const std::map<std::string, double>& p, uint64_t) {
  const double g = p.at("scale");
  BodySpec b;
  b.name = "finger";
  b.root_position = {320 - 75 * g, 260};
  b.path_amplitude = 20;
  // Phalanges of decreasing length; the two distal hinges only flex (one way).
  b.links.push_back(link("proximal", -1, 70 * g, 26 * g, {0, 0}, -0.2, -1.0, 1.0));
  b.links.push_back(link("middle", 0, 45 * g, 22 * g, {70 * g, 0}, 0.0, 0.0, 1.4));
  b.links.push_back(link("distal", 1, 35 * g, 18 * g, {45 * g, 0}, 0.0, 0.0, 1.2));
  SceneSpec s;
  s.name = "finger";
  s.bodies.push_back(b);
  return s;
}

BodySpec human_body(double g, bool legs, Eigen::Vector2d pelvis) {
  BodySpec b;
  b.name = "human";
  b.root_position = pelvis;
  b.path_amplitude = 25;
  b.turn_amplitude = 0.15;
  // The torso's x-axis points up the spine from the pelvis.
  b.links.push_back(link("torso", -1, 130 * g, 60 * g, {0, 0}, kUp, -0.15, 0.15));
  b.links.push_back(link("head", 0, 55 * g, 42 * g, {132 * g, 0}, 0.0, -0.5, 0.5));
  for (int side : {-1, 1}) {
    const std::string s = side < 0 ? "left" : "right";
    const int upper_arm = static_cast<int>(b.links.size());
    // Arms hang beside the torso (relative angle ≈ π) and swing out and forward.
    b.links.push_back(link(s + "_upper_arm", 0, 70 * g, 20 * g, {122 * g, side * 42 * g},
                           M_PI - side * 0.5, -1.0, 1.0));
    b.links.push_back(link(s + "_forearm", upper_arm, 65 * g, 16 * g, {70 * g, 0}, 0.0,
                           side < 0 ? -1.6 : 0.0, side < 0 ? 0.0 : 1.6));
  }
  if (legs) {
    for (int side : {-1, 1}) {
      const std::string s = side < 0 ? "left" : "right";
      const int thigh = static_cast<int>(b.links.size());
      b.links.push_back(link(s + "_thigh", 0, 85 * g, 26 * g, {-4 * g, side * 17 * g},
                             M_PI - side * 0.25, -0.6, 0.6));
      b.links.push_back(link(s + "_shin", thigh, 80 * g, 22 * g, {85 * g, 0}, 0.0,
                             side < 0 ? 0.0 : -1.2, side < 0 ? 1.2 : 0.0));
    }
  }
  return b;
}

SceneSpec human(const std::map<std::string, double>& p, uint64_t) {
  const double g = p.at("scale");
  const bool legs = p.at("legs") != 0;
  SceneSpec s;
  s.name = "human";
  s.bodies.push_back(human_body(g, legs, Eigen::Vector2d(320, legs ? 290 : 360)));
  return s;
}

SceneSpec two_objects(const std::map<std::string, double>& p, uint64_t) {
  SceneSpec s;
  s.name = "two-objects";
  BodySpec left = chain_body("left", 2, 90, 28, {60, 150});
  BodySpec right = chain_body("right", 3, 70, 24, {360, 330});
  right.links[0].rest_angle = -0.3;
  s.bodies = {left, right};
  s.background_points = static_cast<int>(p.at("background"));
  s.background_shift = p.at("shift");
  return s;
}

SceneSpec random_tree(const std::map<std::string, double>& p, uint64_t seed) {
  Random random(seed, 101);
  const int n = static_cast<int>(p.at("links"));
  BodySpec b;
  b.name = "random";
  b.root_position = {320, 240};
  for (int j = 0; j < n; ++j) {
    const double length = random.uniform(50, 110), width = random.uniform(16, 36);
    if (j == 0) {
      b.links.push_back(link("link0", -1, length, width, {0, 0}, random.uniform(-M_PI, M_PI),
                             -0.3, 0.3));
      continue;
    }
    const int parent = random.integer(0, j - 1);
    const LinkSpec& q = b.links[parent];
    // Hinged at the parent's far end or somewhere along its side.
    const bool at_end = random.uniform() < 0.6;
    const Eigen::Vector2d hinge =
        at_end ? Eigen::Vector2d(q.length, 0)
               : Eigen::Vector2d(random.uniform(0.3, 0.9) * q.length,
                                 (random.uniform() < 0.5 ? -0.5 : 0.5) * q.width);
    const double rest = at_end ? random.uniform(-0.6, 0.6)
                               : (hinge.y() < 0 ? -1 : 1) * random.uniform(0.8, 1.8);
    b.links.push_back(link("link" + std::to_string(j), parent, length, width, hinge, rest, -1.0, 1.0));
  }
  SceneSpec s;
  s.name = "random";
  s.bodies.push_back(b);
  return s;
}

using Builder = SceneSpec (*)(const std::map<std::string, double>&, uint64_t);

struct Entry {
  SceneInfo info;
  Builder build;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {{"chain", "a chain of k box links, the root driven along a smooth path",
        {{"links", 3, 2, 8, "number of links k", true},
         {"length", 110, 40, 300, "link length, px"},
         {"width", 30, 10, 100, "link width, px"}}},
       chain},
      {{"finger", "three phalanges of decreasing length (the paper's sequence 2)",
        {{"scale", 1.5, 0.5, 3, "size factor (1: phalanges of 70, 45, 35 px)"}}},
       finger},
      {{"human", "torso, head, two two-link arms and optionally two two-link legs (sequence 1)",
        {{"scale", 0.9, 0.4, 1.5, "size factor (1: torso 130 px)"},
         {"legs", 1, 0, 1, "1: with legs, 0: upper body only", true}}},
       human},
      {{"two-objects", "two independent chains (2 and 3 links) and a translating background",
        {{"background", 60, 0, 2000, "background points", true},
         {"shift", 80, 0, 1000, "background translation over the sequence, px"}}},
       two_objects},
      {{"random", "a random tree of box links with random sizes (for sweeps; drawn from --seed)",
        {{"links", 5, 2, 10, "number of links", true}}},
       random_tree},
  };
  return all;
}

}  // namespace

const std::vector<SceneInfo>& scene_catalogue() {
  static const std::vector<SceneInfo> infos = [] {
    std::vector<SceneInfo> out;
    for (const Entry& e : entries()) out.push_back(e.info);
    return out;
  }();
  return infos;
}

SceneSpec make_scene(const std::string& name, const std::map<std::string, double>& params,
                     uint64_t seed) {
  for (const Entry& e : entries()) {
    if (e.info.name != name) continue;
    std::map<std::string, double> values;
    for (const ParamSpec& p : e.info.params) values[p.name] = p.value;
    for (const auto& [key, value] : params) {
      const auto spec = std::find_if(e.info.params.begin(), e.info.params.end(),
                                     [&key = key](const ParamSpec& p) { return p.name == key; });
      if (spec == e.info.params.end()) {
        std::string known;
        for (const ParamSpec& p : e.info.params) known += (known.empty() ? "" : ", ") + p.name;
        throw Error("scene " + name + " has no parameter '" + key + "' (it has: " + known + ")");
      }
      if (!(value >= spec->min && value <= spec->max) ||
          (spec->integer && value != std::floor(value))) {
        std::ostringstream msg;
        msg << "scene " << name << ": parameter " << key << " must be "
            << (spec->integer ? "an integer" : "a number") << " in [" << spec->min << ", "
            << spec->max << "], got " << value;
        throw Error(msg.str());
      }
      values[key] = value;
    }
    return e.build(values, seed);
  }
  std::string known;
  for (const Entry& e : entries()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw Error("unknown scene '" + name + "' (scenes: " + known + ")");
}

}  // namespace armature::synth
