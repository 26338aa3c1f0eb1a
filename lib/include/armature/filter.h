// Stage 2 — spatio-temporal filtering (paper Sec. 3, "Detect points on different objects").
//
// The length variation of an edge e over the F frames is
//     Δ(e) = max_{0 ≤ t1, t2 < F} (‖e_t1‖ − ‖e_t2‖) = max_t ‖e_t‖ − min_t ‖e_t‖.
// A triangle is *relevant* iff all three of its edges have Δ(e) < ε_r, and *separating*
// otherwise. Connected components of relevant triangles, two triangles being adjacent when
// they share an edge, are the detected objects.
//
// Beyond the paper (option `adaptive`, on by default, off in ExtractOptions::paper()): tracker
// noise alone makes a rigid edge's length vary, by about s · 2√(2 ln F) over F frames for a
// per-frame length noise s, so a fixed ε_r fails once s grows (results/sweep_noise.md: at σ = 2 px
// every triangle is separating). With `adaptive` the threshold is
//     max(ε_r, 1.25 · s · 2√(2 ln F)),
// s estimated from the frame-to-frame length changes d_e(t) = ‖e_t‖ − ‖e_{t−1}‖ as
// s = median over edges of mean_t |d_e(t)| · √(π/2) / √2 (for Gaussian noise E|d| = σ_d √(2/π)
// and σ_d = s√2; the median over edges discounts the edges that span a joint).
#pragma once

#include "armature/settings.h"
#include "armature/triangulate.h"
#include "armature/types.h"

#include <string>
#include <vector>

namespace armature {

struct FilterOptions {
  // ε_r, pixels: an edge whose length varies by this much or more over the sequence separates
  // parts or objects. Paper Table 1: 20 (human), 10 (finger), 15 (synthetic). Range (0, ∞).
  double max_length_variation = 15.0;
  // Raise the threshold above ε_r when the tracks are noisier than it allows (see above).
  bool adaptive = true;

  // Empty when valid, else what is wrong, naming the setting.
  std::string validate() const;
};

// eps_r, adaptive_eps_r.
const SettingsTable<FilterOptions>& filter_settings();

struct FilterResult {
  std::vector<double> length_variation;  // Δ(e) per edge of the triangulation, pixels
  std::vector<bool> relevant;            // per triangle
  std::vector<int> object;               // per triangle: object id, -1 for separating triangles
  int num_objects = 0;                   // objects are numbered by their lowest triangle
  double length_noise = 0;               // s, the estimated per-frame length noise, pixels
  double threshold = 0;                  // the threshold used, pixels (ε_r unless adaptive)
};

// `threads` worker threads share the edges; the result does not depend on it.
FilterResult filter_triangles(const Trajectories& tracks, const Triangulation& tri,
                              const FilterOptions& options, int threads = 1);

}  // namespace armature
