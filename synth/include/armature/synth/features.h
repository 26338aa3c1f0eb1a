// Feature points on the simulated bodies, and the noise a tracker and a soft body add.
//
// Sampling: points are drawn uniformly inside each link's box by dart throwing, `density`
// points per 1000 px² of box, no two closer than `spacing`, none within `clearance` of one of
// the link's hinges; each stays attached at its place in the link's frame.
//
// Observed position of point i on link l at frame t (normalised time s = t / (F − 1)):
//     p_i(t) = hinge_l(t) + R(angle_l(t)) (q_i + e_l(q_i, s)) + σ n_i(t),
// q_i its attachment, n_i(t) independent standard normal per coordinate, and the elastic field
//     e_l(q, s) = elastic · sqrt(2/K) Σ_k u_k sin(w_k · q + 2π c_k s + φ_k),   K = 4,
// with unit directions u_k, wave vectors |w_k| = 2π/λ_k (λ_k ∈ [40, 120] px), c_k ∈ [1, 4]
// cycles over the sequence: smooth in space and time, RMS amplitude `elastic` per point, as skin
// and cloth move around the bone.
//
// Extra tracks: a rigid background (the scene's background_points, uniform over the image,
// translating by background_shift along a random direction over the sequence); `sliding` points
// that stay fixed in the image within 4–14 px of a random joint (the paper's chin case); and
// round(outliers · N) random walks (velocity v ← 0.9 v + 2 px · n, from a uniform start).
// Tracker noise σ applies to all of them, the elastic field to link points only.
//
// Dropout: round(dropout · N) tracks, drawn at random, are not seen over one interval of frames,
// its length uniform in [F/10, F/2] (at least one frame), its start uniform where it fits: a
// point that something covers for a while, and that the tracker then finds again.
//
// Life: with life > 0, each point's track is then cut into consecutive tracks whose lengths are
// exponential with mean `life` frames (at least one frame), each a new point id: a tracker that
// loses points at a constant rate and starts new tracks where they were. No track is then seen
// in every frame unless a length drawn exceeds the sequence.
#pragma once

#include "armature/synth/scene.h"
#include "armature/synth/simulate.h"
#include "armature/settings.h"
#include "armature/types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace armature::synth {

struct FeatureOptions {
  double density = 10;    // points per 1000 px² of link box, (0, 100]
  double spacing = 7;     // least distance between two points of one link, px, [0, 100]
  double clearance = 6;   // least distance of a point from its link's hinges, px, [0, 100]
  double elastic = 0;     // RMS elastic displacement, px, [0, 50]
  double sigma = 0;       // tracker noise, standard deviation per coordinate, px, [0, 50]
  double outliers = 0;    // random-walk tracks as a fraction of the other points, [0, 1]
  int sliding = 0;        // points fixed in the image near joints, [0, 1000]
  double dropout = 0;     // fraction of tracks with a gap (occluded for a while), [0, 1]
  double life = 0;        // mean track length, frames; 0: one track per point, [0, 100000]
  uint64_t seed = 0;

  std::string validate() const;
};

// density, spacing, clearance, elastic, sigma, outliers, sliding, dropout, life (the seed is
// SynthOptions').
const SettingsTable<FeatureOptions>& feature_settings();

enum class PointKind { kLink, kBackground, kSliding, kOutlier };
std::string to_string(PointKind kind);

struct PointTruth {
  PointKind kind = PointKind::kLink;
  int part = -1;    // global link id; the background's part id for background points; −1 else
  int object = -1;  // body index; the background's object id; −1 for sliding points and outliers
};

struct Features {
  Trajectories tracks;             // point ids 0..N−1
  std::vector<PointTruth> truth;   // per point (per track, with life)
  int background_part = -1;        // part id of the background, −1 without one
};

Features render_features(const SceneSpec& scene, const Simulation& sim,
                         const FeatureOptions& options);

// The elastic fields e_l(q, s) above, one per link, as render_features draws them from
// options.seed (and so as a rendered video shows them).
class ElasticField {
 public:
  ElasticField(int links, const FeatureOptions& options);
  // Adds the displacement of attachment q (px, link frame) of `link` at normalised time s to
  // *out, wave by wave.
  void add(int link, const Eigen::Vector2d& q, double s, Eigen::Vector2d* out) const;
  bool zero() const { return gain_ == 0; }
  // A bound on |e|: every wave adds at most gain.
  double max_displacement() const { return fields_.empty() ? 0 : gain_ * static_cast<double>(fields_[0].size()); }

 private:
  struct Wave {
    Eigen::Vector2d direction, wave_vector;
    double cycles, phase;
  };
  std::vector<std::vector<Wave>> fields_;
  double gain_ = 0;
};

// How far the background translates over the whole sequence, px: background_shift along a
// heading drawn from the seed (as render_features draws it); zero without background points.
Eigen::Vector2d background_translation(const SceneSpec& scene, uint64_t seed);

}  // namespace armature::synth
