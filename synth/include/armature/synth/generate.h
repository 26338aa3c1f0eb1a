// A synthetic sequence from a named scene: simulate, place features, add noise, keep the truth.
#pragma once

#include "armature/synth/features.h"
#include "armature/synth/scene.h"
#include "armature/synth/simulate.h"
#include "armature/synth/truth.h"
#include "armature/types.h"

#include <cstdint>
#include <map>
#include <string>

namespace armature::synth {

struct SynthOptions {
  std::string scene = "chain";
  std::map<std::string, double> params;  // scene parameters (scene_catalogue() lists them)
  int frames = 300;                      // [2, 100000]
  FeatureOptions features;               // its seed is replaced by `seed`
  SimulationOptions simulation;          // its frames and seed are replaced by these
  uint64_t seed = 0;

  // Empty when valid, else what is wrong, naming the setting. Scene parameters are checked by
  // make_scene().
  std::string validate() const;
};

// scene, frames, seed, substeps, amplitude, then feature_settings(): the flags of `armature synth`.
const SettingsTable<SynthOptions>& synth_settings();

struct SynthOutput {
  Trajectories tracks;
  Truth truth;
  // What made them, for rendering the video (render.h).
  SceneSpec scene;
  Simulation simulation;
  FeatureOptions features;  // with the seed used
};

// Throws Error on invalid options, an unknown scene or parameter.
SynthOutput generate(const SynthOptions& options);

// Writes DIR/tracks.csv and DIR/truth.json (creating DIR); both are written to temporary files
// first, so an error leaves neither.
void write_synth_output(const SynthOutput& output, const std::string& dir);

}  // namespace armature::synth
