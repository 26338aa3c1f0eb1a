// Feature sampling, elastic field, tracker noise, background, sliding points and outliers.
#include "armature/synth/features.h"

#include "armature/synth/random.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace armature::synth {
namespace {

constexpr uint32_t kSamplingStream = 303, kElasticStream = 304, kNoiseStream = 305,
                   kExtraStream = 306, kDropoutStream = 307, kLifeStream = 308;
constexpr int kWaves = 4;

struct Attachment {
  int link;
  Eigen::Vector2d q;  // px, in the link's frame
};


// Each point's track cut into consecutive tracks of lengths max(1, round(L)), L exponential of
// mean options.life, each a new point of the same truth; those seen in no frame (dropout) are
// left out. Ids are renumbered 0..M−1 in order of point, then of time.
void cut_into_lives(const FeatureOptions& options, Features* features) {
  const Trajectories& in = features->tracks;
  const int frames = in.num_frames;
  Random life(options.seed, kLifeStream);
  Trajectories out;
  out.num_frames = frames;
  std::vector<PointTruth> truth;
  for (int i = 0; i < in.num_points(); ++i) {
    for (int first = 0; first < frames;) {
      const double length = -options.life * std::log(1 - life.uniform());
      const int last = std::min(frames - 1, first + std::max(0, static_cast<int>(std::lround(length)) - 1));
      bool seen = false;
      for (int t = first; t <= last && !seen; ++t) seen = in.visible(t, i);
      if (seen) {
        out.point_ids.push_back(out.num_points());
        truth.push_back(features->truth[i]);
        out.seen.resize(out.p_image.size() + frames, 0);
        out.p_image.resize(out.p_image.size() + frames, Eigen::Vector2d::Constant(std::nan("")));
        const size_t row = out.p_image.size() - frames;
        for (int t = first; t <= last; ++t) {
          if (!in.visible(t, i)) continue;
          out.p_image[row + t] = in.at(t, i);
          out.seen[row + t] = 1;
        }
      }
      first = last + 1;
    }
  }
  if (std::all_of(out.seen.begin(), out.seen.end(), [](uint8_t s) { return s == 1; })) out.seen.clear();
  features->tracks = std::move(out);
  features->truth = std::move(truth);
}

}  // namespace

const SettingsTable<FeatureOptions>& feature_settings() {
  static const SettingsTable<FeatureOptions> table = {
      member_setting("density", &FeatureOptions::density, "points per 1000 px^2", {0, 100, true, false},
                     "Density of feature points on each link"),
      member_setting("spacing", &FeatureOptions::spacing, "px", {0, 100},
                     "Least distance between points of a link"),
      member_setting("clearance", &FeatureOptions::clearance, "px", {0, 100},
                     "Least distance of a point from a hinge"),
      member_setting("elastic", &FeatureOptions::elastic, "px", {0, 50},
                     "Elastic noise: RMS of a smooth displacement field on each link"),
      member_setting("sigma", &FeatureOptions::sigma, "px", {0, 50},
                     "Tracker noise: Gaussian standard deviation per coordinate"),
      member_setting("outliers", &FeatureOptions::outliers, "fraction", {0, 1},
                     "Random-walk tracks as a fraction of the other points"),
      member_setting("sliding", &FeatureOptions::sliding, "", {0, 1000},
                     "Points fixed in the image near joints (the paper's chin case)"),
      member_setting("dropout", &FeatureOptions::dropout, "fraction", {0, 1},
                     "Tracks not seen over one interval of frames (occluded, then found again)"),
      member_setting("life", &FeatureOptions::life, "frames", {0, 100000},
                     "Mean length of a track: each point's is cut into tracks of exponential lengths, each "
                     "a new track, as a tracker loses points and finds them again (0: one track per point)"),
  };
  return table;
}

std::string FeatureOptions::validate() const { return validate_settings(feature_settings(), *this); }

std::string to_string(PointKind kind) {
  switch (kind) {
    case PointKind::kLink: return "link";
    case PointKind::kBackground: return "background";
    case PointKind::kSliding: return "sliding";
    case PointKind::kOutlier: return "outlier";
  }
  return "?";
}

ElasticField::ElasticField(int links, const FeatureOptions& options)
    : gain_(options.elastic * std::sqrt(2.0 / kWaves)) {
  Random random(options.seed, kElasticStream);
  fields_.resize(links);
  for (auto& field : fields_) {
    for (int k = 0; k < kWaves; ++k) {
      Wave w;
      const double a = random.uniform(0, 2 * M_PI), b = random.uniform(0, 2 * M_PI);
      const double lambda = random.uniform(40, 120);
      w.direction = {std::cos(a), std::sin(a)};
      w.wave_vector = (2 * M_PI / lambda) * Eigen::Vector2d(std::cos(b), std::sin(b));
      w.cycles = random.uniform(1, 4);
      w.phase = random.uniform(0, 2 * M_PI);
      field.push_back(w);
    }
  }
}

void ElasticField::add(int link, const Eigen::Vector2d& q, double s, Eigen::Vector2d* out) const {
  for (const Wave& w : fields_[link]) {
    *out += gain_ * w.direction * std::sin(w.wave_vector.dot(q) + 2 * M_PI * w.cycles * s + w.phase);
  }
}

Eigen::Vector2d background_translation(const SceneSpec& scene, uint64_t seed) {
  if (scene.background_points <= 0) return Eigen::Vector2d::Zero();
  Random extra(seed, kExtraStream);
  const double heading = extra.uniform(0, 2 * M_PI);
  return scene.background_shift * Eigen::Vector2d(std::cos(heading), std::sin(heading));
}

Features render_features(const SceneSpec& scene, const Simulation& sim,
                         const FeatureOptions& options) {
  // Links of all bodies in global order, with their body and the hinges in their own frame.
  std::vector<const LinkSpec*> links;
  std::vector<int> body_of;
  std::vector<std::vector<Eigen::Vector2d>> hinges;
  for (size_t b = 0; b < scene.bodies.size(); ++b) {
    const int first = static_cast<int>(links.size());
    for (const LinkSpec& l : scene.bodies[b].links) {
      hinges.emplace_back();
      if (l.parent >= 0) {
        hinges.back().push_back(Eigen::Vector2d::Zero());
        hinges[first + l.parent].push_back(l.hinge_in_parent);
      }
      links.push_back(&l);
      body_of.push_back(static_cast<int>(b));
    }
  }
  const int frames = static_cast<int>(sim.poses.size());

  // Attachments by dart throwing.
  Random sampling(options.seed, kSamplingStream);
  std::vector<Attachment> attached;
  for (size_t l = 0; l < links.size(); ++l) {
    const LinkSpec& spec = *links[l];
    const int wanted = static_cast<int>(std::lround(options.density * spec.length * spec.width / 1000));
    std::vector<Eigen::Vector2d> points;
    for (int attempt = 0; attempt < 50 * wanted && static_cast<int>(points.size()) < wanted; ++attempt) {
      const Eigen::Vector2d q(sampling.uniform(0, spec.length), sampling.uniform(-0.5, 0.5) * spec.width);
      bool ok = true;
      for (const auto& h : hinges[l]) ok = ok && (q - h).norm() >= options.clearance;
      for (const auto& p : points) ok = ok && (q - p).norm() >= options.spacing;
      if (ok) points.push_back(q);
    }
    for (const auto& q : points) attached.push_back({static_cast<int>(l), q});
  }

  const ElasticField elastic(static_cast<int>(links.size()), options);

  Features out;
  std::vector<std::vector<Eigen::Vector2d>> p(frames);
  for (int t = 0; t < frames; ++t) {
    const double s = frames > 1 ? static_cast<double>(t) / (frames - 1) : 0.0;
    for (const Attachment& a : attached) {
      Eigen::Vector2d q = a.q;
      if (!elastic.zero()) elastic.add(a.link, a.q, s, &q);
      const LinkPose& pose = sim.poses[t][a.link];
      p[t].push_back(pose.hinge + Eigen::Rotation2Dd(pose.angle) * q);
    }
  }
  for (const Attachment& a : attached) out.truth.push_back({PointKind::kLink, a.link, body_of[a.link]});

  Random extra(options.seed, kExtraStream);
  if (scene.background_points > 0) {
    out.background_part = static_cast<int>(links.size());
    const int object = static_cast<int>(scene.bodies.size());
    const Eigen::Vector2d shift = background_translation(scene, options.seed);
    extra.uniform();  // the heading's draw, which background_translation made
    for (int k = 0; k < scene.background_points; ++k) {
      const Eigen::Vector2d start(extra.uniform(0, scene.width), extra.uniform(0, scene.height));
      for (int t = 0; t < frames; ++t) p[t].push_back(start + shift * t / std::max(1, frames - 1));
      out.truth.push_back({PointKind::kBackground, out.background_part, object});
    }
  }
  if (!sim.joints.empty()) {
    for (int k = 0; k < options.sliding; ++k) {
      const JointTrack& j = sim.joints[extra.integer(0, static_cast<int>(sim.joints.size()) - 1)];
      const double r = extra.uniform(4, 14), a = extra.uniform(0, 2 * M_PI);
      const Eigen::Vector2d fixed = j.track[0] + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      for (int t = 0; t < frames; ++t) p[t].push_back(fixed);
      out.truth.push_back({PointKind::kSliding, -1, -1});
    }
  }
  const int walks = static_cast<int>(std::lround(options.outliers * out.truth.size()));
  for (int k = 0; k < walks; ++k) {
    Eigen::Vector2d x(extra.uniform(0, scene.width), extra.uniform(0, scene.height));
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    for (int t = 0; t < frames; ++t) {
      p[t].push_back(x);
      v = 0.9 * v + 2.0 * Eigen::Vector2d(extra.normal(), extra.normal());
      x += v;
    }
    out.truth.push_back({PointKind::kOutlier, -1, -1});
  }

  if (options.sigma > 0) {
    Random noise(options.seed, kNoiseStream);
    for (auto& frame : p) {
      for (auto& q : frame) q += options.sigma * Eigen::Vector2d(noise.normal(), noise.normal());
    }
  }
  out.tracks = Trajectories::from_frames(p);
  const int n = out.tracks.num_points();
  const int cut = static_cast<int>(std::lround(options.dropout * n));
  if (cut > 0) {
    Random dropout(options.seed, kDropoutStream);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    for (int k = 0; k < cut; ++k) std::swap(order[k], order[dropout.integer(k, n - 1)]);  // Fisher–Yates
    out.tracks.seen.assign(out.tracks.p_image.size(), 1);
    for (int k = 0; k < cut; ++k) {
      const int length = std::max(1, static_cast<int>(std::lround(dropout.uniform(0.1, 0.5) * frames)));
      const int start = dropout.integer(0, frames - length);
      for (int t = start; t < start + length; ++t) {
        const size_t slot = static_cast<size_t>(order[k]) * frames + t;
        out.tracks.seen[slot] = 0;
        out.tracks.p_image[slot] = Eigen::Vector2d::Constant(std::nan(""));
      }
    }
  }
  if (options.life > 0) cut_into_lives(options, &out);
  return out;
}

}  // namespace armature::synth
