// Synthetic video of a simulated scene: what a camera would see of the bodies whose tracks
// render_features (features.h) samples, so that a real tracker can be run on it and its tracks
// scored against the same truth.
//
// Each link is drawn as its box, textured with a seeded pattern of its own (random colour cells
// of `cell` px, smoothed a little so that the rendering does not alias) that moves with it: the
// pixel p of link l at frame t shows the texture at the attachment q that the features' formula
// places at p, p = hinge_l(t) + R(angle_l(t)) (q + e_l(q, s)), solved for q by fixed-point steps.
// Links are drawn in the scene's order (later ones over earlier ones), over a textured
// background that translates as the background points do (still, without them). Then Gaussian
// blur and Gaussian image noise, both optional.
//
// The label map of a frame holds, per pixel, 1 + the global link id drawn there, or
// 1 + the number of links for the background: the truth, pixel by pixel, for tracks that a
// tracker finds in the video (label_tracks).
#pragma once

#include "armature/settings.h"
#include "armature/synth/features.h"
#include "armature/synth/scene.h"
#include "armature/synth/simulate.h"
#include "armature/synth/truth.h"
#include "armature/types.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace armature::synth {

struct RenderOptions {
  double cell = 6;      // texture cell size, px, [2, 64]
  double blur = 0;      // Gaussian blur, standard deviation, px, [0, 10]
  double noise = 2;     // Gaussian image noise, standard deviation, grey levels, [0, 64]
  std::string validate() const;
};

// cell, blur, noise (flags render-cell, render-blur, render-noise).
const SettingsTable<RenderOptions>& render_settings();

class VideoRenderer {
 public:
  // `features` gives the elastic field and the seed (as generate() passes them to render_features).
  VideoRenderer(const SceneSpec& scene, const Simulation& sim, const FeatureOptions& features,
                const RenderOptions& options);
  int frames() const { return static_cast<int>(sim_.poses.size()); }
  // Frame t as 8-bit BGR of the scene's size, and its label map (16-bit, see above) if asked.
  void render(int t, cv::Mat* image, cv::Mat* labels = nullptr) const;

 private:
  struct Texture {
    cv::Mat image;          // CV_32FC3, texel (x, y) at link coordinates (x − margin, y − margin − width/2)
    double margin = 0;
  };
  const SceneSpec& scene_;
  const Simulation& sim_;
  RenderOptions options_;
  uint64_t seed_;
  ElasticField elastic_;
  std::vector<const LinkSpec*> links_;
  std::vector<Texture> textures_;
  Texture background_;
  Eigen::Vector2d background_shift_;
};

// Writes DIR/frames/NNNNNN.png, DIR/labels/NNNNNN.png and DIR/video.avi (Motion JPEG): every
// file goes to a temporary name first, and on an error none is left.
void write_video(const VideoRenderer& renderer, const std::string& dir);

// The truth for tracks found in a rendered video (by a tracker, so ids and points of their own):
// each track is the part whose label most of its seen positions fall on, if at least `share` of
// them do and, where the truth has the part's poses, the track stays attached to it (its
// positions in the part's frame within 3 px + 2 × the elastic field's bound of their median: a
// corner that a body's edge makes against the background moves with neither); else an outlier
// (part −1, not scored). The background label makes it a background point, and adds the
// background part when the truth has none (the video's background is then still).
// `label_at(t, x, y)` reads frame t's label map at pixel (x, y), 0 outside the image; frames
// are asked in order.
Truth label_tracks(const Truth& truth, const Trajectories& tracks,
                   const std::function<int(int t, int x, int y)>& label_at, double share = 0.9);

// label_tracks over the label maps DIR/NNNNNN.png that write_video wrote. Throws Error naming a
// missing or unreadable map, or one of the wrong size.
Truth label_tracks_from_maps(const Truth& truth, const Trajectories& tracks, const std::string& dir,
                             double share = 0.9);

}  // namespace armature::synth
