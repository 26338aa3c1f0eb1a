// Rendered video of a simulated scene, its label maps, and the truth for tracks found in it.
#include "armature/synth/render.h"

#include "armature/synth/random.h"

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <system_error>

namespace armature::synth {
namespace {

constexpr uint32_t kTextureStream = 401;
constexpr double kTextureMargin = 2;  // px of texture beyond a link's box, for bilinear reads at its edge
constexpr int kElasticSteps = 3;      // fixed-point steps of q = u − e(q); e's slope is below 0.2

// Random colour cells of `cell` px over a w × h texture, each cell `tint` scaled by a random
// brightness, smoothed by 0.6 px so that the texture does not alias when drawn rotated.
cv::Mat cell_texture(int w, int h, double cell, const cv::Vec3f& tint, double lo, Random* random) {
  const int cw = static_cast<int>(std::ceil(w / cell)) + 1, ch = static_cast<int>(std::ceil(h / cell)) + 1;
  cv::Mat cells(ch, cw, CV_32FC3);
  for (int y = 0; y < ch; ++y) {
    for (int x = 0; x < cw; ++x) {
      const double v = lo + (1 - lo) * random->uniform();
      // Each channel varies a little on its own, so that neighbouring cells differ in colour too.
      cv::Vec3f c;
      for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(tint[k] * v * random->uniform(0.8, 1.0));
      cells.at<cv::Vec3f>(y, x) = c;
    }
  }
  cv::Mat texture(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      texture.at<cv::Vec3f>(y, x) = cells.at<cv::Vec3f>(static_cast<int>(y / cell), static_cast<int>(x / cell));
    }
  }
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 0.6);
  return texture;
}

// Bilinear read of a CV_32FC3 texture at (x, y), clamped to its edge.
cv::Vec3f sample(const cv::Mat& texture, double x, double y) {
  x = std::clamp(x, 0.0, texture.cols - 1.001);
  y = std::clamp(y, 0.0, texture.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const cv::Vec3f* r0 = texture.ptr<cv::Vec3f>(y0);
  const cv::Vec3f* r1 = texture.ptr<cv::Vec3f>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) + (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

std::string frame_name(int t) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", t);
  return name;
}

}  // namespace

const SettingsTable<RenderOptions>& render_settings() {
  static const SettingsTable<RenderOptions> table = {
      member_setting("render-cell", &RenderOptions::cell, "px", {2, 64}, "Texture cell size of the rendered bodies"),
      member_setting("render-blur", &RenderOptions::blur, "px", {0, 10}, "Gaussian blur of the rendered frames"),
      member_setting("render-noise", &RenderOptions::noise, "grey levels", {0, 64},
                     "Gaussian image noise of the rendered frames"),
  };
  return table;
}

std::string RenderOptions::validate() const { return validate_settings(render_settings(), *this); }

VideoRenderer::VideoRenderer(const SceneSpec& scene, const Simulation& sim, const FeatureOptions& features,
                             const RenderOptions& options)
    : scene_(scene),
      sim_(sim),
      options_(options),
      seed_(features.seed),
      elastic_(0, features),
      background_shift_(background_translation(scene, features.seed)) {
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
  for (const BodySpec& body : scene.bodies) {
    for (const LinkSpec& link : body.links) links_.push_back(&link);
  }
  elastic_ = ElasticField(static_cast<int>(links_.size()), features);
  Random random(features.seed, kTextureStream);
  for (const LinkSpec* link : links_) {
    // A bright, saturated tint per link: one channel high, the others drawn.
    cv::Vec3f tint(random.uniform(60, 255), random.uniform(60, 255), random.uniform(60, 255));
    tint[random.integer(0, 2)] = 255;
    Texture t;
    t.margin = kTextureMargin;
    t.image = cell_texture(static_cast<int>(std::ceil(link->length + 2 * t.margin)) + 1,
                           static_cast<int>(std::ceil(link->width + 2 * t.margin)) + 1, options.cell, tint, 0.15,
                           &random);
    textures_.push_back(std::move(t));
  }
  // A darker, grey background, larger than the image by its translation.
  background_.margin = std::abs(background_shift_.x()) + std::abs(background_shift_.y()) + kTextureMargin;
  background_.image =
      cell_texture(scene.width + static_cast<int>(2 * background_.margin) + 1,
                   scene.height + static_cast<int>(2 * background_.margin) + 1, 1.5 * options.cell,
                   cv::Vec3f(110, 110, 110), 0.2, &random);
}

void VideoRenderer::render(int t, cv::Mat* image, cv::Mat* labels) const {
  const int w = scene_.width, h = scene_.height;
  const double s = frames() > 1 ? static_cast<double>(t) / (frames() - 1) : 0.0;
  cv::Mat canvas(h, w, CV_32FC3);
  cv::Mat label_map(h, w, CV_16UC1, cv::Scalar(static_cast<double>(links_.size() + 1)));
  const Eigen::Vector2d shift = background_shift_ * s;
  for (int y = 0; y < h; ++y) {
    cv::Vec3f* row = canvas.ptr<cv::Vec3f>(y);
    for (int x = 0; x < w; ++x) {
      row[x] = sample(background_.image, x - shift.x() + background_.margin, y - shift.y() + background_.margin);
    }
  }
  for (size_t l = 0; l < links_.size(); ++l) {
    const LinkSpec& link = *links_[l];
    const LinkPose& pose = sim_.poses[t][l];
    const Eigen::Rotation2Dd rotation(pose.angle);
    const Eigen::Matrix2d back = rotation.toRotationMatrix().transpose();
    // The box's image bounds, widened by what the elastic field can move it.
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, -link.width / 2), Eigen::Vector2d(0, link.width / 2),
                                         Eigen::Vector2d(link.length, -link.width / 2),
                                         Eigen::Vector2d(link.length, link.width / 2)}) {
      const Eigen::Vector2d p = pose.hinge + rotation * corner;
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
    const double pad = 1 + elastic_.max_displacement();
    const int xa = std::max(0, static_cast<int>(std::floor(x0 - pad))), xb = std::min(w - 1, static_cast<int>(std::ceil(x1 + pad)));
    const int ya = std::max(0, static_cast<int>(std::floor(y0 - pad))), yb = std::min(h - 1, static_cast<int>(std::ceil(y1 + pad)));
    const Texture& texture = textures_[l];
    for (int y = ya; y <= yb; ++y) {
      cv::Vec3f* row = canvas.ptr<cv::Vec3f>(y);
      uint16_t* label_row = label_map.ptr<uint16_t>(y);
      for (int x = xa; x <= xb; ++x) {
        const Eigen::Vector2d u = back * (Eigen::Vector2d(x, y) - pose.hinge);
        Eigen::Vector2d q = u;
        for (int k = 0; k < kElasticSteps && !elastic_.zero(); ++k) {
          Eigen::Vector2d e = Eigen::Vector2d::Zero();
          elastic_.add(static_cast<int>(l), q, s, &e);
          q = u - e;
        }
        if (q.x() < 0 || q.x() > link.length || std::abs(q.y()) > link.width / 2) continue;
        row[x] = sample(texture.image, q.x() + texture.margin, q.y() + link.width / 2 + texture.margin);
        label_row[x] = static_cast<uint16_t>(l + 1);
      }
    }
  }
  if (options_.blur > 0) cv::GaussianBlur(canvas, canvas, cv::Size(0, 0), options_.blur);
  if (options_.noise > 0) {
    cv::Mat noise(h, w, CV_32FC3);
    cv::RNG rng(seed_ * 1000003 + static_cast<uint64_t>(t) + 1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options_.noise);
    canvas += noise;
  }
  canvas.convertTo(*image, CV_8UC3);
  if (labels) *labels = label_map;
}

void write_video(const VideoRenderer& renderer, const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path root(dir), frames = root / "frames", labels = root / "labels";
  std::error_code ec;
  fs::create_directories(frames, ec);
  if (!ec) fs::create_directories(labels, ec);
  if (ec) throw Error(dir + ": cannot create the directory: " + ec.message());
  std::vector<std::pair<fs::path, fs::path>> written;  // temporary, final
  auto remove_written = [&written] {
    std::error_code ignored;
    for (const auto& [tmp, final] : written) fs::remove(tmp, ignored);
  };
  try {
    const fs::path video_tmp = root / ".video.tmp.avi";
    cv::Mat image, label_map;
    renderer.render(0, &image, &label_map);
    cv::VideoWriter video(video_tmp.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                          kFramesPerSecond, image.size());
    if (!video.isOpened()) throw Error(video_tmp.string() + ": cannot open a Motion JPEG video for writing");
    written.emplace_back(video_tmp, root / "video.avi");
    for (int t = 0; t < renderer.frames(); ++t) {
      if (t > 0) renderer.render(t, &image, &label_map);
      for (const auto& [folder, mat] : {std::pair{frames, &image}, std::pair{labels, &label_map}}) {
        const fs::path tmp = folder / (".tmp." + frame_name(t));
        written.emplace_back(tmp, folder / frame_name(t));
        if (!cv::imwrite(tmp.string(), *mat)) throw Error(tmp.string() + ": cannot write the image");
      }
      video.write(image);
    }
    video.release();
    for (const auto& [tmp, final] : written) {
      fs::rename(tmp, final, ec);
      if (ec) throw Error(final.string() + ": cannot write: " + ec.message());
    }
  } catch (...) {
    remove_written();
    throw;
  }
}

Truth label_tracks(const Truth& truth, const Trajectories& tracks,
                   const std::function<int(int t, int x, int y)>& label_at, double share) {
  int links = 0, objects = 0;
  for (const TruthPart& p : truth.parts) {
    links += !p.background;
    objects = std::max(objects, p.object + 1);
  }
  const int labels = links + 2;  // 0: outside the image; 1..links; links + 1: the background
  const int n = tracks.num_points();
  std::vector<int> count(static_cast<size_t>(n) * labels, 0);
  for (int t = 0; t < tracks.num_frames; ++t) {
    for (int i = 0; i < n; ++i) {
      if (!tracks.visible(t, i)) continue;
      const Eigen::Vector2d& p = tracks.at(t, i);
      const int label = label_at(t, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
      if (label < 0 || label >= labels) {
        throw Error("label map of frame " + std::to_string(t) + ": label " + std::to_string(label) +
                    " for a scene of " + std::to_string(links) + " links");
      }
      ++count[static_cast<size_t>(i) * labels + label];
    }
  }
  // A track is attached to a part when its positions in the part's frame stay put: within 3 px
  // of their median, plus twice the most the elastic field can move a point.
  double elastic = 0;
  if (truth.settings.contains("noise") && truth.settings["noise"].contains("elastic")) {
    elastic = truth.settings["noise"]["elastic"].get<double>();
  }
  const double tolerance = 3 + 2 * 4 * elastic * std::sqrt(0.5);
  auto attached = [&](int i, const TruthPart& part) {
    if (part.pose.empty()) return true;  // nothing to check against
    std::vector<double> qx, qy;
    std::vector<Eigen::Vector2d> q;
    for (int t = 0; t < tracks.num_frames; ++t) {
      if (!tracks.visible(t, i)) continue;
      const Eigen::Vector3d& pose = part.pose[t];
      const Eigen::Vector2d d = tracks.at(t, i) - pose.head<2>();
      q.push_back(part.background ? d : Eigen::Rotation2Dd(-pose.z()) * d);
      qx.push_back(q.back().x());
      qy.push_back(q.back().y());
    }
    std::nth_element(qx.begin(), qx.begin() + qx.size() / 2, qx.end());
    std::nth_element(qy.begin(), qy.begin() + qy.size() / 2, qy.end());
    const Eigen::Vector2d middle(qx[qx.size() / 2], qy[qy.size() / 2]);
    return std::all_of(q.begin(), q.end(), [&](const Eigen::Vector2d& v) { return (v - middle).norm() <= tolerance; });
  };
  TruthPart still_background{links, objects, -1, "background", 0, 0, true, {}};
  for (const TruthPart& p : truth.parts) {
    if (p.background) still_background = p;
  }
  if (still_background.pose.empty() && !truth.parts.empty() && !truth.parts[0].pose.empty()) {
    still_background.pose.assign(truth.parts[0].pose.size(), Eigen::Vector3d::Zero());  // a still background
  }
  Truth out = truth;
  out.points.clear();
  bool background_seen = false;
  for (int i = 0; i < n; ++i) {
    const int* c = count.data() + static_cast<size_t>(i) * labels;
    const int best = static_cast<int>(std::max_element(c, c + labels) - c);
    TruthPoint point;
    point.id = tracks.point_ids[i];
    const bool on_background = best == links + 1;
    if (best > 0 && c[best] >= share * tracks.seen_frames(i) &&
        attached(i, on_background ? still_background : truth.parts[best - 1])) {
      point.part = best - 1;
      point.kind = on_background ? PointKind::kBackground : PointKind::kLink;
      background_seen = background_seen || on_background;
      point.object = on_background ? objects : truth.parts[point.part].object;
    } else {
      point.kind = PointKind::kOutlier;
    }
    out.points.push_back(point);
  }
  const bool has_background =
      std::any_of(truth.parts.begin(), truth.parts.end(), [](const TruthPart& p) { return p.background; });
  if (background_seen && !has_background) out.parts.push_back(still_background);
  return out;
}

Truth label_tracks_from_maps(const Truth& truth, const Trajectories& tracks, const std::string& dir, double share) {
  int loaded = -1;
  cv::Mat map;
  return label_tracks(
      truth, tracks,
      [&](int t, int x, int y) {
        if (t != loaded) {
          const std::string path = (std::filesystem::path(dir) / frame_name(t)).string();
          map = cv::imread(path, cv::IMREAD_UNCHANGED);
          if (map.empty()) throw Error(path + ": cannot read the label map of frame " + std::to_string(t));
          if (map.type() != CV_16UC1 || map.cols != truth.width || map.rows != truth.height) {
            throw Error(path + ": expected a 16-bit label map of " + std::to_string(truth.width) + " x " +
                        std::to_string(truth.height) + " px");
          }
          loaded = t;
        }
        return x < 0 || y < 0 || x >= map.cols || y >= map.rows ? 0 : map.at<uint16_t>(y, x);
      },
      share);
}

}  // namespace armature::synth
