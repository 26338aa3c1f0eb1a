// generate(): scene → Box2D → features → trajectories and truth.
#include "armature/synth/generate.h"

#include "armature/json.h"
#include "armature/trajectories_io.h"

#include <filesystem>
#include <system_error>

namespace armature::synth {

const SettingsTable<SynthOptions>& synth_settings() {
  static const SettingsTable<SynthOptions> table = [] {
    SettingsTable<SynthOptions> t;
    std::vector<std::string> scenes;
    for (const SceneInfo& info : scene_catalogue()) scenes.push_back(info.name);
    t.push_back(string_choice_setting("scene", &SynthOptions::scene, scenes, "Scene (--list shows them)"));
    t.push_back(member_setting("frames", &SynthOptions::frames, "", {2, 100000},
                               "Video frames (30 per simulated second)"));
    t.push_back(member_setting("seed", &SynthOptions::seed, "", {0, 0x1p64, false, true},
                               "Seed of every random draw"));
    const SettingsTable<SimulationOptions> simulation = {
        member_setting("substeps", &SimulationOptions::substeps, "", {1, 100}, "Box2D steps per video frame"),
        member_setting("amplitude", &SimulationOptions::amplitude, "factor", {0.05, 4},
                       "Scales every joint's motion (and range) about the centre of its range")};
    const SettingsTable<SynthOptions> nested = nested_settings(simulation, &SynthOptions::simulation);
    t.insert(t.end(), nested.begin(), nested.end());
    const SettingsTable<SynthOptions> features = nested_settings(feature_settings(), &SynthOptions::features);
    t.insert(t.end(), features.begin(), features.end());
    return t;
  }();
  return table;
}

std::string SynthOptions::validate() const { return validate_settings(synth_settings(), *this); }

SynthOutput generate(const SynthOptions& options) {
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
  const SceneSpec scene = make_scene(options.scene, options.params, options.seed);
  SimulationOptions sim_options = options.simulation;
  sim_options.frames = options.frames;
  sim_options.seed = options.seed;
  const Simulation sim = simulate(scene, sim_options);
  FeatureOptions feature_options = options.features;
  feature_options.seed = options.seed;
  Features features = render_features(scene, sim, feature_options);

  SynthOutput out;
  out.tracks = std::move(features.tracks);
  Truth& t = out.truth;
  t.scene = scene.name;
  t.seed = options.seed;
  t.frames = options.frames;
  t.width = scene.width;
  t.height = scene.height;
  t.settings["parameters"] = nlohmann::ordered_json::object();
  for (const SceneInfo& info : scene_catalogue()) {
    if (info.name != scene.name) continue;
    for (const ParamSpec& p : info.params) {
      const auto given = options.params.find(p.name);
      t.settings["parameters"][p.name] = given == options.params.end() ? p.value : given->second;
    }
  }
  const FeatureOptions& f = options.features;
  t.settings["features"] = {{"density", f.density}, {"spacing", f.spacing}, {"clearance", f.clearance}};
  t.settings["noise"] = {{"sigma", f.sigma}, {"elastic", f.elastic}, {"outliers", f.outliers},
                         {"sliding", f.sliding}};
  if (f.dropout > 0) t.settings["noise"]["dropout"] = f.dropout;
  if (f.life > 0) t.settings["noise"]["life"] = f.life;
  t.settings["simulation"] = {{"substeps", sim_options.substeps}, {"amplitude", sim_options.amplitude},
                              {"velocity_iterations", sim_options.velocity_iterations},
                              {"position_iterations", sim_options.position_iterations}};
  for (size_t i = 0; i < features.truth.size(); ++i) {
    const PointTruth& p = features.truth[i];
    t.points.push_back({static_cast<int>(i), p.kind, p.part, p.object});
  }
  int id = 0;
  for (size_t b = 0; b < scene.bodies.size(); ++b) {
    const int first = id;
    for (const LinkSpec& l : scene.bodies[b].links) {
      t.parts.push_back({id, static_cast<int>(b), l.parent < 0 ? -1 : first + l.parent, l.name,
                         l.length, l.width, false, {}});
      for (const auto& frame : sim.poses) {
        t.parts.back().pose.emplace_back(frame[id].hinge.x(), frame[id].hinge.y(), frame[id].angle);
      }
      ++id;
    }
  }
  if (features.background_part >= 0) {
    t.parts.push_back({features.background_part, static_cast<int>(scene.bodies.size()), -1,
                       "background", 0, 0, true, {}});
    const Eigen::Vector2d shift = background_translation(scene, options.seed);
    for (int frame = 0; frame < options.frames; ++frame) {
      const Eigen::Vector2d d = shift * frame / std::max(1, options.frames - 1);
      t.parts.back().pose.emplace_back(d.x(), d.y(), 0.0);
    }
  }
  for (const JointTrack& j : sim.joints) {
    t.joints.push_back({{j.parent, j.child}, j.track, j.constraint_error});
  }
  t.max_constraint_error = sim.max_constraint_error;
  out.scene = scene;
  out.simulation = sim;
  out.features = feature_options;
  return out;
}

void write_synth_output(const SynthOutput& output, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the directory: " + ec.message());
  const std::string tracks = (std::filesystem::path(dir) / "tracks.csv").string();
  const std::string truth = (std::filesystem::path(dir) / "truth.json").string();
  // Both texts are made before either file is touched; each write is atomic.
  const std::string csv = trajectories_to_csv(output.tracks);
  const std::string json = truth_to_json(output.truth).dump(1) + "\n";
  write_text_file_atomic(tracks, csv);
  try {
    write_text_file_atomic(truth, json);
  } catch (...) {
    std::filesystem::remove(tracks, ec);
    throw;
  }
}

}  // namespace armature::synth
