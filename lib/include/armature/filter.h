// Stage 2 — spatio-temporal filtering (paper Sec. 3, "Detect points on different objects").
//
// The length variation of an edge e over the F frames is
//     Δ(e) = max_{0 ≤ t1, t2 < F} (‖e_t1‖ − ‖e_t2‖) = max_t ‖e_t‖ − min_t ‖e_t‖.
// A triangle is *relevant* iff all three of its edges have Δ(e) < ε_r, and *separating*
// otherwise. Connected components of relevant triangles, two triangles being adjacent when they
// share an edge, are the detected objects.
#pragma once

#include "armature/triangulate.h"
#include "armature/types.h"

#include <string>
#include <vector>

namespace armature {

struct FilterOptions {
  // ε_r, pixels: an edge whose length varies by this much or more over the sequence separates
  // parts or objects. Paper Table 1: 20 (human), 10 (finger), 15 (synthetic). Range (0, ∞).
  double max_length_variation = 15.0;

  // Empty when valid, else what is wrong, naming the field.
  std::string validate() const;
};

struct FilterResult {
  std::vector<double> length_variation;  // Δ(e) per edge of the triangulation, pixels
  std::vector<bool> relevant;            // per triangle
  std::vector<int> object;               // per triangle: object id, -1 for separating triangles
  int num_objects = 0;                   // objects are numbered by their lowest triangle
};

// `threads` worker threads share the edges; the result does not depend on it.
FilterResult filter_triangles(const Trajectories& tracks, const Triangulation& tri,
                              const FilterOptions& options, int threads = 1);

}  // namespace armature
