// Seeded benchmark inputs: the analytic chains of armature/synth/analytic.h.
#include "bench_data.h"

#include "armature/synth/analytic.h"

#include <cmath>

namespace armature::bench {
namespace {

constexpr double kLength = 200, kWidth = 60, kAreaPerPoint = 100;

synth::ChainSceneOptions chain(int links, double length, int frames, uint64_t seed) {
  synth::ChainSceneOptions o;
  o.links = links;
  o.length = length;
  o.frames = frames;
  o.swing = 0.9;
  o.frequency_step = 0.3;
  o.origin = {100, 400};
  o.drift = {80, 0};
  o.root_turn = 0.3;
  o.seed = seed;
  return o;
}

}  // namespace

Trajectories chain_tracks(int points, int frames, int links, uint64_t seed) {
  const double scale = std::sqrt(points * kAreaPerPoint / (links * kLength * kWidth));
  synth::ChainSceneOptions o = chain(links, scale * kLength, frames, seed);
  o.width = scale * kWidth;
  o.clearance = 10;
  o.uniform_points = points;
  o.sigma = 0.5;
  return synth::make_chain(o).tracks;
}

std::vector<Part> chain_parts(int count, int frames, uint64_t seed) {
  synth::ChainSceneOptions o = chain(count, kLength, frames, seed);
  o.uniform_points = count;  // the points are not used
  return synth::chain_link_parts(synth::make_chain(o), kLength, 3);
}

}  // namespace armature::bench
