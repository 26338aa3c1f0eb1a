// Stage 2 — edge length variation Δ(e), relevant/separating triangles, objects.
#include "armature/filter.h"

#include "kernels/simd.h"
#include "kernels/spatial_order.h"
#include "median.h"

#include <algorithm>
#include <cmath>

namespace armature {

const SettingsTable<FilterOptions>& filter_settings() {
  static const SettingsTable<FilterOptions> table = {
      member_setting("eps_r", &FilterOptions::max_length_variation, "px", {0, INFINITY, true, true},
                     "eps_r: a triangle is relevant iff each of its edges' length varies by less "
                     "over the sequence"),
      member_setting("adaptive_eps_r", &FilterOptions::adaptive, "", {},
                     "Raise eps_r when the tracks' length noise needs it (false: eps_r as given, "
                     "as the paper does)"),
  };
  return table;
}

std::string FilterOptions::validate() const { return validate_settings(filter_settings(), *this); }

namespace {

// Per edge, over the frames.
struct LengthStatistics {
  double lo = 0, hi = 0;  // min_t ‖e_t‖², max_t ‖e_t‖²
  double steps = 0;       // Σ_t |‖e_t‖ − ‖e_{t−1}‖|, when asked for
};

// The statistics of the segment between tracks a and b (x, y interleaved), each reduced in the
// fixed order of simd::reduce. `buffer` holds `frames` doubles.
ARMATURE_CLONES LengthStatistics length_statistics(const double* a, const double* b, int frames,
                                                   bool steps, double* buffer) {
  double* q = buffer;
  for (int t = 0; t < frames; ++t) {
    const double dx = b[2 * t] - a[2 * t], dy = b[2 * t + 1] - a[2 * t + 1];
    q[t] = dx * dx + dy * dy;
  }
  auto squared = [q](auto type, int t) { return simd::load<decltype(type)>(q + t); };
  LengthStatistics out;
  out.lo = simd::reduce(0, frames, q[0], squared, simd::Min{});
  out.hi = simd::reduce(0, frames, q[0], squared, simd::Max{});
  if (!steps) return out;
  for (int t = 0; t < frames; ++t) q[t] = std::sqrt(q[t]);
  out.steps = simd::reduce(1, frames, 0.0, [q](auto type, int t) {
    using T = decltype(type);
    return simd::abs(simd::load<T>(q + t) - simd::load<T>(q + t - 1));
  }, simd::Sum{});
  return out;
}

}  // namespace

FilterResult filter_triangles(const Trajectories& tracks, const Triangulation& tri,
                              const FilterOptions& options, int threads) {
  FilterResult out;
  out.length_variation.resize(tri.num_edges());
  std::vector<double> mean_change(tri.num_edges(), 0);  // mean_t |d_e(t)|
  const int frames = tracks.num_frames;
  std::vector<Eigen::Vector2d> midpoints(tri.num_edges());
  for (int e = 0; e < tri.num_edges(); ++e) {
    midpoints[e] = (tracks.at(0, tri.edges[e][0]) + tracks.at(0, tri.edges[e][1])) / 2;
  }
  const std::vector<int> order = spatial_order(midpoints);
#pragma omp parallel num_threads(threads)
  {
    std::vector<double> buffer(frames);
#pragma omp for schedule(static)
    for (int k = 0; k < tri.num_edges(); ++k) {
      const int e = order[k];
      const LengthStatistics s =
          length_statistics(tracks.track(tri.edges[e][0])->data(),
                            tracks.track(tri.edges[e][1])->data(), frames, options.adaptive,
                            buffer.data());
      // The square root is monotone: Δ(e) from the squared extremes.
      out.length_variation[e] = std::sqrt(s.hi) - std::sqrt(s.lo);
      mean_change[e] = s.steps / (frames - 1);
    }
  }
  out.threshold = options.max_length_variation;
  if (options.adaptive && !mean_change.empty()) {
    out.length_noise = upper_median(std::move(mean_change)) * std::sqrt(M_PI / 2) / std::sqrt(2.0);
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
