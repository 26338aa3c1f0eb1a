// Stage 3 — accumulated edge orientation O_e(t), triangle orientation O_r(t), Δ(r1, r2).
#include "armature/orientation.h"

#include "simd.h"
#include "spatial_order.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace armature {

namespace {

constexpr double kTanPi8 = 0.41421356237309503, kPi = 3.141592653589793,
                 kPi2 = 1.5707963267948966, kPi4 = 0.7853981633974483;

// atan(z) = z + z·s·g(s), s = z², for |z| ≤ tan(π/8): g is the Chebyshev fit of degree 10 to
// (atan(√s)/√s − 1)/s on [0, tan²(π/8)], kAtanG[k] the coefficient of s^k (mpmath.chebyfit, 50
// digits). Evaluated by Horner's rule, z + z·s·g(s) is within 0.7 ulp of atan over the range;
// the whole of atan2_octant below is tested against std::atan2 (tests/orientation_test.cc).
constexpr double kAtanG[] = {
    -0.3333333333333333,  0.1999999999999552,  -0.14285714284666542, 0.11111111015256361,
    -0.09090904578123903, 0.07692183190826087, -0.06664511447381948, 0.0585814891280221,
    -0.0508544973794026,  0.03923165829558719, -0.01917688711906226};

// g(s) by Estrin's scheme: the powers s², s⁴, s⁸ and the pairs run side by side, a chain of
// five steps instead of Horner's ten.
inline double atan_g(double s) {
  const double s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  const double q0 = kAtanG[0] + kAtanG[1] * s, q1 = kAtanG[2] + kAtanG[3] * s,
               q2 = kAtanG[4] + kAtanG[5] * s, q3 = kAtanG[6] + kAtanG[7] * s,
               q4 = kAtanG[8] + kAtanG[9] * s;
  const double r0 = q0 + q1 * s2, r1 = q2 + q3 * s2, r2 = q4 + kAtanG[10] * s2;
  return (r0 + r1 * s4) + r2 * s8;
}

// atan2(y, x) without branches, so that it vectorises: the angle of (|x|, |y|) is reduced to
// atan(z), |z| ≤ tan(π/8), by the octant — r = min/max of |x|, |y|, and for r > tan(π/8)
// atan(r) = π/4 + atan((r − 1)/(r + 1)), both in one division — then unfolded by the signs.
// NaN where x = y = 0 (0/0) or the operands are not finite: the caller falls back to std::atan2.
inline double atan2_octant(double y, double x) {
  const double ay = std::abs(y), ax = std::abs(x);
  const bool steep = ay > ax;
  const double num = steep ? ax : ay, den = steep ? ay : ax;
  const bool mid = num > kTanPi8 * den;
  const double z = (mid ? num - den : num) / (mid ? num + den : den), s = z * z;
  double a = z + z * s * atan_g(s);
  a = mid ? kPi4 + a : a;
  a = steep ? kPi2 - a : a;
  a = x < 0 ? kPi - a : a;
  return y < 0 ? -a : a;
}

// Cross and dot product of the segment a→b at frame t−1 with itself at t; positions are
// interleaved (x, y) per frame.
inline void cross_dot(const double* a, const double* b, int t, double* cross, double* dot) {
  const double ux0 = b[2 * t - 2] - a[2 * t - 2], uy0 = b[2 * t - 1] - a[2 * t - 1];
  const double ux1 = b[2 * t] - a[2 * t], uy1 = b[2 * t + 1] - a[2 * t + 1];
  *cross = ux0 * uy1 - uy0 * ux1;
  *dot = ux0 * ux1 + uy0 * uy1;
}

// theta[t − begin] = θ(t) = atan2(cross, dot) of the segment from track a to track b, for the
// frames begin ≤ t < end (begin ≥ 1).
ARMATURE_CLONES void turns(const double* a, const double* b, int begin, int end, double* theta) {
  int any_nan = 0;
  for (int t = begin; t < end; ++t) {
    double cross, dot;
    cross_dot(a, b, t, &cross, &dot);
    theta[t - begin] = atan2_octant(cross, dot);
    any_nan |= theta[t - begin] != theta[t - begin];
  }
  if (!any_nan) return;
  for (int t = begin; t < end; ++t) {
    if (theta[t - begin] != theta[t - begin]) {  // a segment of length zero, or an overflow
      double cross, dot;
      cross_dot(a, b, t, &cross, &dot);
      theta[t - begin] = std::atan2(cross, dot);
    }
  }
}

// out[t] = (θ1 + θ2 + θ3)(t) / 3, t < n: a triangle's mean turn.
ARMATURE_CLONES void mean_of_three(const double* t1, const double* t2, const double* t3, int n,
                                   double* out) {
  for (int t = 0; t < n; ++t) out[t] = (t1[t] + t2[t] + t3[t]) / 3.0;
}

// column[k][t] = column[k][t − 1] + mean[k·stride + t] for 0 ≤ t < n and each of the G columns
// (column[k][−1] is the previous frame's sum): G running sums held in registers side by side, so
// that none waits on its own last addition more than once per G.
template <int G>
void accumulate(const double* mean, int stride, int n, double* const* column) {
  double running[G];
  for (int k = 0; k < G; ++k) running[k] = column[k][-1];
  for (int t = 0; t < n; ++t) {
    for (int k = 0; k < G; ++k) {
      running[k] += mean[k * stride + t];
      column[k][t] = running[k];
    }
  }
}

ARMATURE_CLONES double max_abs_difference(const double* a, const double* b, int n) {
  simd::Vec lanes = {};
  int t = 0;
  for (; t + simd::kLanes <= n; t += simd::kLanes) {
    lanes = simd::max(lanes, simd::abs(simd::load(a + t) - simd::load(b + t)));
  }
  double out = 0;
  for (int k = 0; k < simd::kLanes; ++k) out = std::max(out, lanes[k]);
  for (; t < n; ++t) out = std::max(out, std::abs(a[t] - b[t]));
  return out;
}

const double* coordinates(const Trajectories& tracks, int point) { return tracks.track(point)->data(); }

// Asks for frames t0 ≤ t < t1 of a track (x, y interleaved) to be brought into cache. A tile's
// edges read 1 KB here and there of tracks 16 KB apart, where the hardware prefetcher loses the
// stream; asking a few edges ahead took 7–15 % off BM_Orientation at N = 1000, 19–24 % at 4000.
inline void prefetch_frames(const double* track, int t0, int t1) {
  for (const double* p = track + 2 * t0; p < track + 2 * t1; p += 8) __builtin_prefetch(p);
}

}  // namespace

Eigen::VectorXd edge_orientation(const Trajectories& tracks, int a, int b) {
  Eigen::VectorXd o(tracks.num_frames);
  o[0] = 0;
  turns(coordinates(tracks, a), coordinates(tracks, b), 1, tracks.num_frames, o.data() + 1);
  for (int t = 1; t < tracks.num_frames; ++t) o[t] += o[t - 1];
  return o;
}

Signals triangle_orientations(const Trajectories& tracks, const Triangulation& tri,
                              const std::vector<int>& triangles, int threads,
                              const std::vector<std::array<int, 2>>* pairs,
                              std::vector<double>* pair_dissimilarity) {
  const int frames = tracks.num_frames, n = static_cast<int>(triangles.size());
  Signals out(frames, n);
  const int num_pairs = pairs ? static_cast<int>(pairs->size()) : 0;
  if (pairs) {
    if (!pair_dissimilarity) throw Error("triangle_orientations: pairs given without an output for their Δ");
    for (const auto& [c1, c2] : *pairs) {
      if (c1 < 0 || c2 < 0 || c1 >= n || c2 >= n) {
        throw Error("triangle_orientations: pair (" + std::to_string(c1) + ", " +
                    std::to_string(c2) + ") is not of two of the " + std::to_string(n) + " columns");
      }
    }
    pair_dissimilarity->assign(num_pairs, 0.0);
  }
  if (n == 0) return out;
  out.row(0).setZero();
  // The work is split, never the arithmetic: each column is made the same way whoever makes it.
  // The triangles go in Morton order of their centroids, in blocks of consecutive ones, and each
  // thread takes a range of blocks. A block needs few edges, whose turns it computes once (an
  // edge on the border of two blocks is turned by both), and goes through the frames in tiles:
  // one tile of a block's tracks and turns (well under 1 MB) stays in L2 while its triangles
  // read it. Against one share of half the triangles per thread, whose tile did not fit
  // at N = 4000, blocks made BM_Orientation 26–31 % faster there on one thread, 13–16 % on two.
  std::vector<Eigen::Vector2d> centroids(n);
  for (int k = 0; k < n; ++k) {
    const auto& v = tri.triangles[triangles[k]];
    centroids[k] = (tracks.at(0, v[0]) + tracks.at(0, v[1]) + tracks.at(0, v[2])) / 3;
  }
  const std::vector<int> order = spatial_order(centroids);
  std::vector<int> position(n);  // of each column in `order`
  for (int i = 0; i < n; ++i) position[order[i]] = i;
  constexpr int kTile = 64;
  constexpr size_t kAhead = 4;  // edges between a prefetch and the turns that read it
  // Triangles go in groups whose running sums advance together, frame by frame: one sum alone
  // would wait on each addition before the next.
  constexpr int kGroup = 8;
  constexpr int kBlock = 512;  // triangles, at most: and at least one block for each thread
  const int blocks = std::max((n + kBlock - 1) / kBlock, std::min(threads, n));
  const int block_size = (n + blocks - 1) / blocks;
  // The block of each pair whose triangles are in one block (its Δ grows tile by tile), else −1.
  std::vector<int> pair_block(num_pairs);
  for (int k = 0; k < num_pairs; ++k) {
    const int p = position[(*pairs)[k][0]] / block_size, q = position[(*pairs)[k][1]] / block_size;
    pair_block[k] = p == q ? p : -1;
  }
  std::vector<std::vector<int>> block_pairs(blocks);
  for (int k = 0; k < num_pairs; ++k) {
    if (pair_block[k] >= 0) block_pairs[pair_block[k]].push_back(k);
  }
#pragma omp parallel num_threads(threads)
  {
    std::vector<int> local(tri.num_edges(), -1), edges;
    std::vector<std::array<int, 3>> corners;  // per triangle of the block: its edges' local ids
    std::vector<double> theta, mean(kGroup * kTile);
#pragma omp for schedule(static)
    for (int block = 0; block < blocks; ++block) {
      const int begin = block * block_size, end = std::min(n, begin + block_size);
      // This block's edges, each with its tile of turns.
      edges.clear();
      corners.clear();
      for (int i = begin; i < end; ++i) {
        std::array<int, 3> c;
        for (int j = 0; j < 3; ++j) {
          const int e = tri.triangle_edges[triangles[order[i]]][j];
          if (local[e] < 0) {
            local[e] = static_cast<int>(edges.size());
            edges.push_back(e);
          }
          c[j] = local[e];
        }
        corners.push_back(c);
      }
      for (int e : edges) local[e] = -1;
      theta.resize(edges.size() * kTile);
      for (int t0 = 1; t0 < frames; t0 += kTile) {
        const int t1 = std::min(frames, t0 + kTile);
        for (size_t j = 0; j < edges.size(); ++j) {
          if (j + kAhead < edges.size()) {
            const auto& next = tri.edges[edges[j + kAhead]];
            prefetch_frames(coordinates(tracks, next[0]), t0 - 1, t1);
            prefetch_frames(coordinates(tracks, next[1]), t0 - 1, t1);
          }
          const auto& ab = tri.edges[edges[j]];
          turns(coordinates(tracks, ab[0]), coordinates(tracks, ab[1]), t0, t1, &theta[j * kTile]);
        }
        for (int g = begin; g < end; g += kGroup) {
          const int g_end = std::min(end, g + kGroup);
          for (int i = g; i < g_end; ++i) {
            const auto& c = corners[i - begin];
            mean_of_three(&theta[c[0] * kTile], &theta[c[1] * kTile], &theta[c[2] * kTile],
                          t1 - t0, &mean[(i - g) * kTile]);
          }
          double* column[kGroup];
          for (int i = g; i < g_end; ++i) column[i - g] = &out(t0, order[i]);
          if (g_end - g == kGroup) {
            accumulate<kGroup>(mean.data(), kTile, t1 - t0, column);
          } else {
            for (int i = 0; i < g_end - g; ++i) accumulate<1>(&mean[i * kTile], kTile, t1 - t0, &column[i]);
          }
        }
        for (int k : block_pairs[block]) {
          const auto& [c1, c2] = (*pairs)[k];
          double& d = (*pair_dissimilarity)[k];
          d = std::max(d, max_abs_difference(&out(t0, c1), &out(t0, c2), t1 - t0));
        }
      }
    }
    // The pairs across blocks, from the whole columns.
#pragma omp for schedule(static)
    for (int k = 0; k < num_pairs; ++k) {
      if (pair_block[k] < 0) {
        (*pair_dissimilarity)[k] = dissimilarity(out.col((*pairs)[k][0]), out.col((*pairs)[k][1]));
      }
    }
  }
  return out;
}

double dissimilarity(const Eigen::Ref<const Eigen::VectorXd>& s1,
                     const Eigen::Ref<const Eigen::VectorXd>& s2) {
  return max_abs_difference(s1.data(), s2.data(), static_cast<int>(s1.size()));
}

}  // namespace armature
