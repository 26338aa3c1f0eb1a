// Sweep configs, the run plan, parallel execution and CSV rows.
#include "armature/eval/sweep.h"

#include "armature/eval/oracle.h"
#include "armature/eval/peers.h"
#include "armature/eval/process.h"
#include "armature/json.h"
#include "armature/model_json.h"
#include "armature/synth/generate.h"
#include "armature/synth/render.h"
#include "armature/track.h"
#include "armature/trajectories_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace armature::eval {
namespace {

using Json = nlohmann::ordered_json;

void check_keys(const Json& j, const std::set<std::string>& allowed, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": expected an object");
  for (const auto& [key, value] : j.items()) {
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw Error(where + ": unknown key \"" + key + "\" (expected one of: " + list + ")");
    }
  }
}

// The settings a method may give: those that change results (threads are the sweep's).
const SettingsTable<ExtractOptions>& method_settings() {
  static const SettingsTable<ExtractOptions> table = [] {
    SettingsTable<ExtractOptions> t;
    for (const Setting<ExtractOptions>& s : extract_settings()) {
      if (s.changes_result) t.push_back(s);
    }
    return t;
  }();
  return table;
}

bool is_synth_axis(const std::string& key) {
  return std::count(synth_axes().begin(), synth_axes().end(), key) > 0;
}

// The values of one axis of a grid, each checked as the setting it is.
std::vector<Json> axis_values(const std::string& key, const Json& values, const std::string& where) {
  if (!values.is_array() || values.empty()) throw Error(where + "." + key + ": expected an array of at least one value");
  for (const Json& v : values) {
    if (key == "tracker") {
      if (!v.is_string() || (v != "synth" && v != "klt")) {
        throw Error(where + ".tracker: expected \"synth\" (the simulator's tracks) or \"klt\" (KLT tracks of the "
                    "rendered video), got " + v.dump());
      }
    } else if (is_synth_axis(key)) {
      synth::SynthOptions check;
      apply_setting(synth::synth_settings(), key, v, where, &check);
    } else {
      ExtractOptions check;
      apply_setting(method_settings(), key, v, where, &check);
    }
  }
  return std::vector<Json>(values.begin(), values.end());
}

// The point of a grid at one value per axis, on top of the axes' defaults: synth's, but no
// noise of any kind unless an axis gives it.
NoisePoint grid_point(const std::vector<std::pair<std::string, Json>>& values, int frames, const std::string& where) {
  NoisePoint n;
  synth::SynthOptions& so = n.data;
  so.frames = frames;
  so.features.sigma = so.features.elastic = so.features.outliers = 0;
  so.features.sliding = 0;
  so.features.dropout = so.features.life = 0;
  for (const auto& [key, value] : values) {
    if (key == "tracker") {
      n.tracker = value.get<std::string>();
    } else if (is_synth_axis(key)) {
      apply_setting(synth::synth_settings(), key, value, where, &so);
    } else {
      n.settings[key] = value;
    }
  }
  return n;
}

// The data axes' values, comma-separated in synth_axes() order: the CSV's cells.
std::string point_text(const NoisePoint& n) {
  std::string text;
  for (const std::string& key : synth_axes()) {
    text += key == "tracker" ? n.tracker
                             : setting_text(known_setting(synth::synth_settings(), key, "sweep axes"), n.data);
    if (key != synth_axes().back()) text += ",";
  }
  return text;
}

}  // namespace

const std::vector<std::string>& synth_axes() {
  static const std::vector<std::string> axes = {"frames",  "sigma",   "elastic", "outliers",
                                                "sliding", "density", "spacing", "amplitude", "dropout",
                                                "life",    "tracker"};
  return axes;
}

std::string SceneEntry::label() const {
  if (params.empty()) return scene;
  std::string s = scene + "(";
  bool first = true;
  for (const auto& [k, v] : params) {
    s += (first ? "" : ";") + k + "=" + shortest_text(v);
    first = false;
  }
  return s + ")";
}

void apply_method_settings(const Json& settings, const std::string& where, ExtractOptions* o) {
  if (!settings.is_object()) throw Error(where + ": expected an object of settings");
  // "paper" first, whatever its place: the other keys change the paper's method.
  if (settings.contains("paper") && json_field<bool>(settings, "paper", where)) *o = ExtractOptions::paper();
  for (const auto& [key, value] : settings.items()) {
    if (key != "paper" && key != "method") apply_setting(method_settings(), key, value, where, o);
  }
}

void apply_method_setting_text(const std::string& key, const std::string& text, const std::string& where,
                               ExtractOptions* o) {
  apply_setting_text(method_settings(), key, text, where, o);
}

MethodSpec parse_method(const std::string& name, const Json& settings, const std::string& where) {
  MethodSpec m;
  m.name = name;
  if (settings.is_object() && settings.contains("method")) {
    m = method_of_kind(json_field<std::string>(settings, "method", where), where + ".method");
    m.name = name;
    if (m.kind == MethodKind::kCommand) {
      if (settings.size() != 2 || !settings.contains("command")) {
        throw Error(where + ": a command method takes the key \"command\" and no other");
      }
      const auto& command = settings["command"];
      if (!command.is_array() || command.empty()) {
        throw Error(where + ".command: expected an array of strings, the program and its arguments");
      }
      for (const auto& a : command) {
        if (!a.is_string()) throw Error(where + ".command: expected strings only, got " + a.dump());
        m.command.push_back(a.get<std::string>());
      }
      for (const char* needed : {"{tracks}", "{model}"}) {
        if (std::none_of(m.command.begin(), m.command.end(),
                         [&](const std::string& a) { return a.find(needed) != std::string::npos; })) {
          throw Error(where + ".command: needs " + needed + " in an argument");
        }
      }
      return m;
    }
    if (m.kind == MethodKind::kOracle && settings.size() != 1) throw Error(where + ": the oracle takes no settings");
  }
  Json rest = settings;
  if (settings.is_object() && settings.contains("told")) {
    m.told = json_field<bool>(settings, "told", where);
    if (m.kind == MethodKind::kSsc && !m.told) throw Error(where + ".told: ssc is always told the number of parts");
    if (m.kind == MethodKind::kBaselineTriangles && m.told) {
      throw Error(where + ".told: the paper's baselines cannot be told the number of parts");
    }
    rest.erase("told");
  }
  apply_method_settings(rest, where, &m.options);
  if (m.told && m.kind == MethodKind::kExtract && !m.options.motion.enabled) {
    throw Error(where + ".told: told the number of parts, the method needs motion_groups (stage 5b)");
  }
  return m;
}

MethodSpec parse_method_flag(const std::string& text) {
  const size_t eq = text.find('=');
  const std::string name = text.substr(0, eq);
  if (eq == std::string::npos || name.empty() || name.find_first_of(",\"|`/\n\r") != std::string::npos) {
    throw Error("--method " + text + ": expected NAME=JSON, NAME non-empty and without commas, quotes, |, `, / or "
                "line breaks");
  }
  const std::string where = "--method " + name;
  Json settings;
  try {
    settings = Json::parse(text.substr(eq + 1));
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(where + ": the settings are not JSON (" + e.what() + ")");
  }
  return parse_method(name, settings, where);
}

SweepConfig parse_sweep_config(const Json& j, const std::string& source) {
  check_keys(j, {"name", "frames", "seeds", "scenes", "grids", "methods"}, source);
  SweepConfig c;
  if (j.contains("name")) c.name = json_field<std::string>(j, "name", source);
  // The name is the output files' name inside -o: a plain file name, never a path.
  if (c.name.empty() || c.name.front() == '.' || c.name.size() > 100 ||
      c.name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
          std::string::npos) {
    throw Error(source + ".name: must be 1 to 100 letters, digits, '_', '-' or '.', not starting with "
                         "'.' (it names the output files), got \"" + c.name + "\"");
  }
  // frames and seeds are synth's settings, checked as such (no truncation, no wrapping).
  synth::SynthOptions checked;
  if (j.contains("frames")) {
    apply_setting(synth::synth_settings(), "frames", j["frames"], source, &checked);
    c.frames = checked.frames;
  }
  for (const Json& seed : json_array(j, "seeds", source)) {
    apply_setting(synth::synth_settings(), "seed", seed, source + ".seeds", &checked);
    c.seeds.push_back(checked.seed);
  }
  if (c.seeds.empty()) throw Error(source + ".seeds: needs at least one seed");

  const Json& scenes = json_array(j, "scenes", source);
  if (scenes.empty()) throw Error(source + ".scenes: needs at least one scene");
  for (size_t i = 0; i < scenes.size(); ++i) {
    const std::string where = source + ": scenes[" + std::to_string(i) + "]";
    check_keys(scenes[i], {"scene", "params"}, where);
    SceneEntry e;
    e.scene = json_field<std::string>(scenes[i], "scene", where);
    if (scenes[i].contains("params")) e.params = json_field<std::map<std::string, double>>(scenes[i], "params", where);
    try {
      synth::make_scene(e.scene, e.params, 0);  // names and ranges, before any run starts
    } catch (const Error& err) {
      throw Error(where + ": " + err.what());
    }
    c.scenes.push_back(std::move(e));
  }

  const Json& grids = json_array(j, "grids", source);
  if (grids.empty()) throw Error(source + ".grids: needs at least one grid");
  std::set<std::string> seen;
  for (size_t g = 0; g < grids.size(); ++g) {
    const std::string where = source + ": grids[" + std::to_string(g) + "]";
    if (!grids[g].is_object()) throw Error(where + ": expected an object of axes");
    std::vector<std::pair<std::string, std::vector<Json>>> axes;
    for (const auto& [key, values] : grids[g].items()) {
      if (!is_synth_axis(key) && !find_setting(method_settings(), key)) {
        std::string list;
        for (const std::string& a : synth_axes()) list += a + ", ";
        for (const std::string& k : result_keys(method_settings())) list += k + ", ";
        throw Error(where + ": unknown axis \"" + key + "\" (expected one of: " + list.substr(0, list.size() - 2) + ")");
      }
      axes.emplace_back(key, axis_values(key, values, where));
    }
    // The size, before any point is made: a few kilobytes of config can ask for billions.
    double points = 1;
    for (const auto& axis : axes) points *= static_cast<double>(axis.second.size());
    const double extractions = points * static_cast<double>(c.scenes.size() * c.seeds.size());
    if (extractions > kMaxSweepExtractions) {
      char text[64];
      std::snprintf(text, sizeof text, "%.0f", points);
      throw Error(where + ": " + text + " points x " + std::to_string(c.scenes.size()) + " scene(s) x " +
                  std::to_string(c.seeds.size()) + " seed(s) is more than " +
                  std::to_string(static_cast<long>(kMaxSweepExtractions)) + " runs; split the sweep");
    }
    // Every combination, the last axis fastest.
    std::vector<size_t> at(axes.size(), 0);
    for (bool more = true; more;) {
      std::vector<std::pair<std::string, Json>> values;
      for (size_t a = 0; a < axes.size(); ++a) values.emplace_back(axes[a].first, axes[a].second[at[a]]);
      NoisePoint n = grid_point(values, c.frames, where);
      if (seen.insert(point_text(n) + n.settings.dump()).second) c.noise.push_back(std::move(n));
      more = false;
      for (size_t a = axes.size(); a-- > 0;) {
        if (++at[a] < axes[a].second.size()) {
          more = true;
          break;
        }
        at[a] = 0;
      }
    }
  }

  if (!j.contains("methods") || !j["methods"].is_object() || j["methods"].empty()) {
    throw Error(source + ".methods: needs an object of at least one named method");
  }
  for (const auto& [name, settings] : j["methods"].items()) {
    if (name.empty() || name.find_first_of(",\"\n\r") != std::string::npos) {
      throw Error(source + ".methods: the name \"" + name +
                  "\" must be non-empty, without commas, quotes or line breaks (it is a CSV field)");
    }
    c.methods.push_back(parse_method(name, settings, source + ": methods." + name));
  }
  return c;
}

void apply_method_kind(const std::string& kind, ExtractOptions* options) {
  if (kind == "baseline-threshold") options->pyramid.criterion = MergeCriterion::kThreshold;
}

MethodSpec method_of_kind(const std::string& kind, const std::string& where) {
  MethodSpec m;
  m.name = kind;
  if (kind == "extract") return m;
  if (kind == "baseline-threshold" || kind == "baseline-triangles") {  // the paper's, with a Fig. 4 baseline
    m.options = ExtractOptions::paper();
    apply_method_kind(kind, &m.options);
    if (kind == "baseline-triangles") m.kind = MethodKind::kBaselineTriangles;
    return m;
  }
  const std::map<std::string, MethodKind> others = {{"oracle", MethodKind::kOracle},
                                                     {"ssc", MethodKind::kSsc},
                                                     {"ransac", MethodKind::kRansac},
                                                     {"command", MethodKind::kCommand}};
  const auto it = others.find(kind);
  if (it == others.end()) {
    throw Error(where + ": expected \"extract\", \"oracle\", \"ssc\", \"ransac\", \"command\", "
                "\"baseline-threshold\" or \"baseline-triangles\", got \"" + kind + "\"");
  }
  m.kind = it->second;
  m.told = m.kind == MethodKind::kSsc || m.kind == MethodKind::kRansac;
  return m;
}

Model method_model(const MethodSpec& m, const Trajectories& tracks, int groups, uint64_t seed,
                   const ExtractOptions& options) {
  switch (m.kind) {
    case MethodKind::kSsc:
    case MethodKind::kRansac:
      return peer_model(m.kind == MethodKind::kSsc ? Peer::kSsc : Peer::kRansac, tracks, groups, seed, options);
    case MethodKind::kBaselineTriangles:
      return baseline_triangles(tracks, options);
    case MethodKind::kExtract:
      return extract(tracks, options, groups);
    case MethodKind::kOracle:
    case MethodKind::kCommand:
      break;
  }
  throw Error("method " + m.name + ": the oracle and command methods need a run's truth and files");
}

SweepConfig read_sweep_config(const std::string& path) {
  return parse_sweep_config(parse_json(read_text_file(path), path), path);
}

std::vector<Run> plan_runs(const SweepConfig& c) {
  std::vector<Run> runs;
  for (size_t s = 0; s < c.scenes.size(); ++s) {
    for (const NoisePoint& n : c.noise) {
      for (uint64_t seed : c.seeds) {
        runs.push_back({static_cast<int>(runs.size()), static_cast<int>(s), n, seed});
      }
    }
  }
  return runs;
}

ExtractOptions method_options(const MethodSpec& m, const Run& run) {
  ExtractOptions o = m.options;
  for (const auto& [key, value] : run.noise.settings.items()) apply_setting(method_settings(), key, value, "grid", &o);
  o.num_threads = 1;  // runs, not stages, share the cores
  return o;
}

namespace {

int true_parts(const synth::Truth& truth) {
  std::set<int> parts;
  for (const synth::TruthPoint& p : truth.points) {
    if (p.part >= 0) parts.insert(p.part);
  }
  return static_cast<int>(parts.size());
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size()) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

Model command_model(const MethodSpec& m, const Trajectories& tracks, int groups, const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("armature-" + std::to_string(getpid()) + "-" + tag + "-" + m.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } cleanup{dir};
  const std::string tracks_path = (dir / "tracks.csv").string(), model = (dir / "model.json").string();
  write_trajectories_csv(tracks, tracks_path);
  std::vector<std::string> argv;
  for (const std::string& a : m.command) {
    argv.push_back(replaced(replaced(replaced(a, "{tracks}", tracks_path), "{model}", model), "{groups}",
                            std::to_string(groups)));
  }
  const auto start = std::chrono::steady_clock::now();
  const ProgramRun r = run_program(argv, (dir / "output.txt").string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string who = "command " + m.command[0];
  if (!r.error.empty()) throw Error(who + ": " + r.error);
  if (r.status != 0) {
    const std::string tail = r.output.size() > 400 ? "…" + r.output.substr(r.output.size() - 400) : r.output;
    throw Error(who + " exited with status " + std::to_string(r.status) + (tail.empty() ? "" : ": " + tail));
  }
  if (!fs::exists(model)) throw Error(who + " exited 0 without writing its model ({model})");
  try {
    Model out = read_model_json(model);
    out.timings = StageTimings{};
    out.timings.total = seconds;
    return out;
  } catch (const Error& e) {
    throw Error(who + " wrote a bad model: " + replaced(e.what(), model, "{model}"));
  }
}

namespace {

// The run's data as a tracker sees it: the scene rendered (render.h, default options), KLT tracks
// of the frames (track.h, default options), and their truth from the frames' label maps.
void klt_data(synth::SynthOutput* data) {
  const synth::VideoRenderer renderer(data->scene, data->simulation, data->features, synth::RenderOptions{});
  Tracker tracker(TrackOptions{});
  std::vector<cv::Mat> maps(renderer.frames());  // 8-bit: a scene has far fewer than 254 links
  for (int t = 0; t < renderer.frames(); ++t) {
    cv::Mat image, labels;
    renderer.render(t, &image, &labels);
    labels.convertTo(maps[t], CV_8U);
    tracker.add(image);
  }
  data->tracks = tracker.tracks();
  data->truth = synth::label_tracks(data->truth, data->tracks, [&maps](int t, int x, int y) {
    return x < 0 || y < 0 || x >= maps[t].cols || y >= maps[t].rows ? 0 : maps[t].at<uint8_t>(y, x);
  });
}

}  // namespace

std::vector<RunResult> execute_run(const SweepConfig& c, const Run& run) {
  synth::SynthOptions so = run.noise.data;
  so.scene = c.scenes[run.scene].scene;
  so.params = c.scenes[run.scene].params;
  so.seed = run.seed;
  const auto start = std::chrono::steady_clock::now();
  synth::SynthOutput data = synth::generate(so);
  if (run.noise.tracker == "klt") klt_data(&data);
  const double synth_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<RunResult> out;
  for (const MethodSpec& m : c.methods) {
    RunResult r;
    r.run = run;
    r.method = m.name;
    r.synth_seconds = synth_seconds;
    try {
      const ExtractOptions options = method_options(m, run);  // runs, not stages, share the cores
      const Model model = m.kind == MethodKind::kOracle    ? oracle_model(data.tracks, data.truth)
                          : m.kind == MethodKind::kCommand ? command_model(m, data.tracks, true_parts(data.truth), "run" + std::to_string(run.index))
                                                           : method_model(m, data.tracks, m.told ? true_parts(data.truth) : 0,
                                                                          run.seed, options);
      r.metrics = score(data.truth, model);
      r.timings = model.timings;
    } catch (const Error& e) {
      r.error = e.what();
    }
    out.push_back(std::move(r));
  }
  // Every method's joint error against the oracle's on this run's data.
  for (size_t k = 0; k < c.methods.size(); ++k) {
    if (c.methods[k].kind != MethodKind::kOracle || !out[k].error.empty()) continue;
    const double limit = out[k].metrics.joints.error_mean;
    for (RunResult& r : out) {
      if (r.error.empty() && limit > 0) r.metrics.joints.error_vs_oracle = r.metrics.joints.error_mean / limit;
    }
    break;
  }
  return out;
}

void execute_runs(const SweepConfig& c, const std::vector<Run>& runs, int jobs,
                  const std::function<void(const std::vector<RunResult>&)>& done) {
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (size_t k; (k = next++) < runs.size();) {
      try {
        std::vector<RunResult> results = execute_run(c, runs[k]);
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) done(results);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = runs.size();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, jobs); ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::string row_key(int run, const std::string& method) { return std::to_string(run) + "," + method; }

std::string csv_header() {
  std::string h = "run,method,scene,seed";
  for (const std::string& axis : synth_axes()) h += "," + axis;
  for (const std::string& key : result_keys(extract_settings())) h += "," + key;
  h += ",error";
  for (const MetricSpec& m : metric_table()) h += "," + m.name;
  h += ",seconds.synth,seconds.extract,seconds.orientation,seconds.pyramid,seconds.joints";
  return h;
}

std::string csv_run_prefix(const SweepConfig& c, const Run& run, const std::string& method) {
  std::ostringstream s;
  s << row_key(run.index, method) << "," << c.scenes[run.scene].label() << "," << run.seed << ","
    << point_text(run.noise);
  return s.str();
}

std::string csv_row(const SweepConfig& c, const RunResult& r) {
  const MethodSpec& m = *std::find_if(c.methods.begin(), c.methods.end(),
                                      [&](const MethodSpec& x) { return x.name == r.method; });
  const ExtractOptions o = method_options(m, r.run);
  std::ostringstream s;
  std::string error = r.error;
  for (char& ch : error) {
    if (ch == ',' || ch == '\n' || ch == '"') ch = ';';
  }
  s << csv_run_prefix(c, r.run, r.method);
  for (const Setting<ExtractOptions>& setting : extract_settings()) {
    if (setting.changes_result) s << "," << (m.kind == MethodKind::kOracle ? "" : setting_text(setting, o));
  }
  s << "," << error;
  for (const MetricField& f : flatten(r.metrics)) {
    s << ",";
    if (r.error.empty() && !std::isnan(f.value)) s << shortest_text(f.value);
  }
  s << "," << shortest_text(r.synth_seconds) << "," << shortest_text(r.timings.total) << "," << shortest_text(r.timings.orientation)
    << "," << shortest_text(r.timings.pyramid) << "," << shortest_text(r.timings.joints);
  return s.str();
}

}  // namespace armature::eval
