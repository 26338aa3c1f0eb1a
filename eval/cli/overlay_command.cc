// `armature overlay TRACKS.csv [--model M] [--truth T] -o PICTURE.png`
#include "commands.h"

#include "armature/filter.h"
#include "armature/model_json.h"
#include "armature/track.h"
#include "armature/trajectories_io.h"
#include "armature/triangulate.h"
#include "armature/eval/hopkins.h"
#include "overlay.h"

#include <algorithm>
#include <filesystem>
#include <functional>

#include <opencv2/imgcodecs.hpp>
#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct OverlayArgs {
  std::string tracks, model, truth, output, video, images, format;
  std::vector<int> frames;
  int width = 0, height = 0;
};

// The images of a folder in name order (image_files, track.h), read when asked for.
std::function<cv::Mat(int)> folder_frames(const std::string& dir, int frames) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir + ": not a folder of frames");
  const std::vector<std::string> files = image_files(dir);
  if (static_cast<int>(files.size()) < frames) {
    throw Error(dir + ": " + std::to_string(files.size()) + " images for " + std::to_string(frames) + " frames of tracks");
  }
  return [files](int t) {
    const cv::Mat image = cv::imread(files.at(t), cv::IMREAD_COLOR);
    if (image.empty()) throw Error(files.at(t) + ": cannot read the image");
    return image;
  };
}

void run_overlay(const OverlayArgs& args) {
  // OpenCV's video writer needs a file to seek in.
  if (args.video == "-") throw Error("--video: a video cannot be written to standard output; name an .avi or .mp4 file");
  if (!args.video.empty()) video_is_mp4(args.video);  // a type it cannot write fails before anything is drawn
  const Trajectories tracks = read_trajectories(args.tracks);
  std::optional<Model> model;
  if (!args.model.empty()) {
    model = read_model_json(args.model);
    check_model_fits(*model, tracks, args.model, args.tracks);
  }
  OverlayInput in;
  in.tracks = &tracks;
  in.model = model ? &*model : nullptr;
  if (model && model->relevance_threshold > 0) {
    // The triangulation and filter of the model's tracks and settings, as extract made them; a
    // model that they do not reproduce (another program's, other settings) is drawn without.
    const Trajectories complete = complete_tracks(tracks);
    if (complete.num_points() >= 3) {
      const Triangulation tri = triangulate(first_frame(complete));
      const FilterResult filter = filter_triangles(complete, tri, model->options.filter);
      if (filter.threshold == model->relevance_threshold) {
        for (size_t e = 0; e < tri.edges.size(); ++e) {
          in.edges.push_back({complete.point_ids[tri.edges[e][0]], complete.point_ids[tri.edges[e][1]],
                              filter.length_variation[e] < filter.threshold});
        }
      }
    }
  }
  if (!args.truth.empty()) {
    const synth::Truth truth = eval::read_truth(args.truth);
    if (truth.frames != tracks.num_frames) {
      throw Error(args.truth + ": " + std::to_string(truth.frames) + " frames, but " + args.tracks +
                  " has " + std::to_string(tracks.num_frames));
    }
    for (const auto& j : truth.joints) in.true_joint_tracks.push_back(j.track);
    in.image_width = truth.width;
    in.image_height = truth.height;
  }
  if (!args.images.empty()) in.frame_image = folder_frames(args.images, tracks.num_frames);
  if (args.output.empty() && args.video.empty()) throw Error("overlay: -o PICTURE and/or --video VIDEO is required");
  std::vector<int> frames = args.frames;
  if (frames.empty()) frames = {0, (tracks.num_frames - 1) / 2, tracks.num_frames - 1};
  if (!args.output.empty()) {
    write_overlay_picture(in, frames, args.width, args.height, args.output, args.format);
    summary_stream(args.output) << "wrote " << args.output << "\n";
  }
  if (!args.video.empty()) {
    write_overlay_video(in, args.width, args.height, args.video);
    summary_stream(args.output) << "wrote " << args.video << " (" << tracks.num_frames << " frames)\n";
  }
}

}  // namespace

void add_overlay_command(CLI::App& app) {
  const auto [cmd, args] = add_command<OverlayArgs>(
      app, "overlay", "Draw frames of a trajectories CSV with a model (parts, triangles, joints) "
                      "and the true joints (green rings) into a PNG, frames side by side",
                      run_overlay);
  cmd->add_option("tracks", args->tracks, "Trajectories CSV")->required();
  cmd->add_option("--model", args->model, "Model JSON from armature extract");
  cmd->add_option("--truth", args->truth, "Truth JSON from armature synth");
  cmd->add_option("--frames", args->frames, "Frames to draw (default: first, middle, last)")->delimiter(',');
  cmd->add_option("--images", args->images,
                  "Folder of the video's frames (in name order, one per frame) to draw over, e.g. the "
                  "frames/ of synth --render");
  cmd->add_option("--width", args->width, "Width of each frame's picture, px (default: the image's); the image is scaled to it")
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--height", args->height, "Height of each frame's picture, px (default: the image's)")
      ->check(CLI::Range(16, 8192));
  cmd->add_option("-o,--output", args->output,
                  "Picture to write, the frames side by side (.png, .jpg, .bmp, .tif; - for standard output)");
  cmd->add_option("--format", args->format, "Picture type (default: the output's extension; png for -)")
      ->check(CLI::IsMember({"png", "jpg", "jpeg", "bmp", "tif", "tiff"}, CLI::ignore_case));
  cmd->add_option("--video", args->video, "Video to write, every frame drawn: .avi (Motion JPEG) or .mp4 (MPEG-4)");
}

}  // namespace armature::cli
