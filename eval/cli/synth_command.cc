// `armature synth --scene NAME ... -o DIR`: a Box2D sequence with its ground truth.
#include "commands.h"
#include "settings_flags.h"

#include "armature/synth/generate.h"
#include "armature/synth/render.h"

#include <iomanip>
#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct SynthArgs {
  synth::SynthOptions options;
  synth::RenderOptions render;
  std::string render_dir;
  std::vector<std::string> params;
  std::string dir;
  bool list = false;
};

void print_catalogue() {
  for (const synth::SceneInfo& info : synth::scene_catalogue()) {
    std::cout << info.name << ": " << info.help << "\n";
    for (const synth::ParamSpec& p : info.params) {
      std::cout << "    -p " << std::left << std::setw(12) << (p.name + "=" + CLI::detail::to_string(p.value))
                << " " << p.help << ", in [" << p.min << ", " << p.max << "]"
                << (p.integer ? ", integer" : "") << "\n";
    }
  }
}

std::map<std::string, double> parse_params(const std::vector<std::string>& items) {
  std::map<std::string, double> out;
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw Error("-p/--param expects NAME=VALUE, got '" + item + "'");
    }
    const std::string name = item.substr(0, eq), text = item.substr(eq + 1);
    size_t used = 0;
    double value = 0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size()) {
      throw Error("-p " + name + ": expected a number, got '" + text + "'");
    }
    out[name] = value;
  }
  return out;
}

void run_synth(const SynthArgs& given) {
  SynthArgs args = given;
  if (args.list) {
    print_catalogue();
    return;
  }
  if (args.dir.empty()) throw Error("synth: -o DIR is required (or --list)");
  args.options.params = parse_params(args.params);
  if (const std::string error = args.render.validate(); !error.empty()) throw Error(error);
  const synth::SynthOutput out = synth::generate(args.options);
  if (!args.render_dir.empty()) {
    const synth::VideoRenderer renderer(out.scene, out.simulation, out.features, args.render);
    synth::write_video(renderer, args.render_dir);
    std::cout << "rendered " << renderer.frames() << " frames of " << out.scene.width << " x " << out.scene.height
              << " px to " << args.render_dir << "/frames, their label maps to " << args.render_dir
              << "/labels and " << args.render_dir << "/video.avi\n";
  }
  synth::write_synth_output(out, args.dir);
  std::cout << "scene " << out.truth.scene << ", seed " << out.truth.seed << ": "
            << out.tracks.num_points() << " points, " << out.truth.frames << " frames, "
            << out.truth.parts.size() << " parts, " << out.truth.joints.size()
            << " joints; Box2D joint error <= " << std::setprecision(2) << out.truth.max_constraint_error
            << " px\nwrote " << args.dir << "/tracks.csv and " << args.dir << "/truth.json\n";
}

}  // namespace

void add_synth_command(CLI::App& app) {
  const auto [cmd, args] = add_command<SynthArgs>(
      app, "synth", "Simulate a planar articulated scene with Box2D and write DIR/tracks.csv and "
                    "DIR/truth.json (nothing is written on error). --list shows the scenes.",
                    run_synth);
  cmd->add_flag("--list", args->list, "List the scenes and their parameters");
  cmd->add_option("-p,--param", args->params, "Scene parameter NAME=VALUE (repeatable; see --list)");
  add_setting_flags(cmd, synth::synth_settings(), &args->options);
  cmd->add_option("-o,--output", args->dir, "Directory to write");
  cmd->add_option("--render", args->render_dir,
                  "Also render the scene as a video into this directory: frames/NNNNNN.png, "
                  "labels/NNNNNN.png (16-bit: 1 + link id, or 1 + links for the background) and "
                  "video.avi; each body textured with its own seeded pattern");
  add_setting_flags(cmd, synth::render_settings(), &args->render);
}

}  // namespace armature::cli
