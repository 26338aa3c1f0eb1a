// Stage 2 — edge length variation Δ(e), relevant/separating triangles, objects.
#include "armature/filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace armature {

std::string FilterOptions::validate() const {
  if (!(max_length_variation > 0) || !std::isfinite(max_length_variation)) {
    return "filter.max_length_variation (ε_r) must be a finite number of pixels > 0, got " +
           std::to_string(max_length_variation);
  }
  return {};
}

FilterResult filter_triangles(const Trajectories& tracks, const Triangulation& tri,
                              const FilterOptions& options, int threads) {
  FilterResult out;
  out.length_variation.resize(tri.num_edges());
  std::vector<double> mean_change(tri.num_edges(), 0);  // mean_t |‖e_t‖ − ‖e_t−1‖|
  const int frames = tracks.num_frames;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int e = 0; e < tri.num_edges(); ++e) {
    const Eigen::Vector2d* a = tracks.track(tri.edges[e][0]);
    const Eigen::Vector2d* b = tracks.track(tri.edges[e][1]);
    // Squared lengths for the extremes: the square root is monotone, so it is taken of them only.
    double lo = std::numeric_limits<double>::infinity(), hi = 0, previous = 0, change = 0;
    for (int t = 0; t < frames; ++t) {
      const double dx = b[t].x() - a[t].x(), dy = b[t].y() - a[t].y();
      const double squared = dx * dx + dy * dy;
      lo = std::min(lo, squared);
      hi = std::max(hi, squared);
      if (options.adaptive) {
        const double length = std::sqrt(squared);
        if (t > 0) change += std::abs(length - previous);
        previous = length;
      }
    }
    out.length_variation[e] = std::sqrt(hi) - std::sqrt(lo);
    mean_change[e] = change / (frames - 1);
  }
  out.threshold = options.max_length_variation;
  if (options.adaptive && !mean_change.empty()) {
    std::nth_element(mean_change.begin(), mean_change.begin() + mean_change.size() / 2, mean_change.end());
    out.length_noise = mean_change[mean_change.size() / 2] * std::sqrt(M_PI / 2) / std::sqrt(2.0);
    const double range = 2 * std::sqrt(2 * std::log(static_cast<double>(frames)));
    out.threshold = std::max(out.threshold, 1.25 * out.length_noise * range);
  }

  out.relevant.resize(tri.num_triangles());
  for (int r = 0; r < tri.num_triangles(); ++r) {
    out.relevant[r] = std::all_of(tri.triangle_edges[r].begin(), tri.triangle_edges[r].end(),
                                  [&](int e) { return out.length_variation[e] < out.threshold; });
  }

  // Connected components of relevant triangles across shared edges, by flood fill in triangle
  // order so that object ids follow the lowest triangle of each object.
  out.object.assign(tri.num_triangles(), -1);
  std::vector<int> stack;
  for (int seed = 0; seed < tri.num_triangles(); ++seed) {
    if (!out.relevant[seed] || out.object[seed] >= 0) continue;
    const int id = out.num_objects++;
    out.object[seed] = id;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int r = stack.back();
      stack.pop_back();
      for (int e : tri.triangle_edges[r]) {
        for (int s : tri.edge_triangles[e]) {
          if (s >= 0 && out.relevant[s] && out.object[s] < 0) {
            out.object[s] = id;
            stack.push_back(s);
          }
        }
      }
    }
  }
  return out;
}

}  // namespace armature
