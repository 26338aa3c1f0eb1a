// Stage 3 in blocks. The work is split, never the arithmetic: each column is made the same way
// whoever makes it. The triangles go in Morton order of their centroids, in blocks of consecutive
// ones, and each thread takes a range of blocks. A block needs few edges, whose turns it computes
// once (an edge on the border of two blocks is turned by both), and goes through the frames in
// tiles: one tile of a block's tracks and turns (well under 1 MB) stays in L2 while its triangles
// read it (bench/BENCH_NOTES.md gives what that and the prefetch measured).
#include "kernels/triangle_signals.h"

#include "kernels/simd.h"
#include "kernels/spatial_order.h"
#include "kernels/turns.h"

#include <algorithm>

namespace armature::kernels {
namespace {

constexpr int kTile = 64;     // frames
constexpr size_t kAhead = 4;  // edges between a prefetch and the turns that read it
// Triangles go in groups whose running sums advance together, frame by frame: one sum alone
// would wait on each addition before the next.
constexpr int kGroup = 8;
constexpr int kBlock = 512;  // triangles, at most: and at least one block for each thread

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

const double* coordinates(const Trajectories& tracks, int point) { return tracks.track(point)->data(); }

// Asks for frames t0 ≤ t < t1 of a track (x, y interleaved) to be brought into cache: a tile's
// edges read 1 KB here and there of tracks 16 KB apart, where the hardware prefetcher loses the
// stream.
inline void prefetch_frames(const double* track, int t0, int t1) {
  for (const double* p = track + 2 * t0; p < track + 2 * t1; p += 8) __builtin_prefetch(p);
}

// The columns in blocks: order[i] is the i-th column in Morton order of the triangles' centroids
// at frame 0, block b holds positions [b · size, (b + 1) · size).
struct Blocks {
  std::vector<int> order, position;  // position[order[i]] = i
  int count = 0, size = 0;
  int of(int column) const { return position[column] / size; }
};

Blocks make_blocks(const Trajectories& tracks, const Triangulation& tri, const std::vector<int>& triangles,
                   int threads) {
  const int n = static_cast<int>(triangles.size());
  std::vector<Eigen::Vector2d> centroids(n);
  for (int k = 0; k < n; ++k) {
    const auto& v = tri.triangles[triangles[k]];
    centroids[k] = (tracks.at(0, v[0]) + tracks.at(0, v[1]) + tracks.at(0, v[2])) / 3;
  }
  Blocks b;
  b.order = spatial_order(centroids);
  b.position.resize(n);
  for (int i = 0; i < n; ++i) b.position[b.order[i]] = i;
  b.count = std::max((n + kBlock - 1) / kBlock, std::min(threads, n));
  b.size = (n + b.count - 1) / b.count;
  return b;
}

// One block's work space: its distinct edges and, per triangle, the local ids of its edges.
struct BlockEdges {
  std::vector<int> local, edges;  // local: per triangulation edge, its id in `edges` or −1
  std::vector<std::array<int, 3>> corners;
  std::vector<double> theta, mean;

  BlockEdges(int num_edges) : local(num_edges, -1), mean(kGroup * kTile) {}

  void collect(const Triangulation& tri, const std::vector<int>& triangles, const Blocks& blocks,
               int begin, int end) {
    edges.clear();
    corners.clear();
    for (int i = begin; i < end; ++i) {
      std::array<int, 3> c;
      for (int j = 0; j < 3; ++j) {
        const int e = tri.triangle_edges[triangles[blocks.order[i]]][j];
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
  }
};

// Frames [t0, t1) of the block's columns: the turns of its edges, then each triangle's running
// sum of their means, kGroup triangles side by side.
void tile(const Trajectories& tracks, const Triangulation& tri, const Blocks& blocks, int begin, int end,
          int t0, int t1, BlockEdges& w, Signals& out) {
  for (size_t j = 0; j < w.edges.size(); ++j) {
    if (j + kAhead < w.edges.size()) {
      const auto& next = tri.edges[w.edges[j + kAhead]];
      prefetch_frames(coordinates(tracks, next[0]), t0 - 1, t1);
      prefetch_frames(coordinates(tracks, next[1]), t0 - 1, t1);
    }
    const auto& ab = tri.edges[w.edges[j]];
    turns(coordinates(tracks, ab[0]), coordinates(tracks, ab[1]), t0, t1, &w.theta[j * kTile]);
  }
  for (int g = begin; g < end; g += kGroup) {
    const int g_end = std::min(end, g + kGroup);
    for (int i = g; i < g_end; ++i) {
      const auto& c = w.corners[i - begin];
      mean_of_three(&w.theta[c[0] * kTile], &w.theta[c[1] * kTile], &w.theta[c[2] * kTile], t1 - t0,
                    &w.mean[(i - g) * kTile]);
    }
    double* column[kGroup];
    for (int i = g; i < g_end; ++i) column[i - g] = &out(t0, blocks.order[i]);
    if (g_end - g == kGroup) {
      accumulate<kGroup>(w.mean.data(), kTile, t1 - t0, column);
    } else {
      for (int i = 0; i < g_end - g; ++i) accumulate<1>(&w.mean[i * kTile], kTile, t1 - t0, &column[i]);
    }
  }
}

}  // namespace

TriangleSignals blocked_triangle_signals(const Trajectories& tracks, const Triangulation& tri,
                                         const std::vector<int>& triangles,
                                         const std::vector<std::array<int, 2>>& pairs, int threads) {
  const int frames = tracks.num_frames, n = static_cast<int>(triangles.size());
  const int num_pairs = static_cast<int>(pairs.size());
  TriangleSignals result;
  Signals& out = result.signals;
  out.resize(frames, n);
  result.dissimilarity.assign(num_pairs, 0.0);
  if (n == 0) return result;
  out.row(0).setZero();
  const Blocks blocks = make_blocks(tracks, tri, triangles, threads);
  // The block of each pair whose triangles are in one block (its Δ grows tile by tile), else −1.
  std::vector<int> pair_block(num_pairs);
  std::vector<std::vector<int>> block_pairs(blocks.count);
  for (int k = 0; k < num_pairs; ++k) {
    const int p = blocks.of(pairs[k][0]);
    pair_block[k] = p == blocks.of(pairs[k][1]) ? p : -1;
    if (pair_block[k] >= 0) block_pairs[p].push_back(k);
  }
#pragma omp parallel num_threads(threads)
  {
    BlockEdges work(tri.num_edges());
#pragma omp for schedule(static)
    for (int block = 0; block < blocks.count; ++block) {
      const int begin = block * blocks.size, end = std::min(n, begin + blocks.size);
      work.collect(tri, triangles, blocks, begin, end);
      for (int t0 = 1; t0 < frames; t0 += kTile) {
        const int t1 = std::min(frames, t0 + kTile);
        tile(tracks, tri, blocks, begin, end, t0, t1, work, out);
        for (int k : block_pairs[block]) {
          double& d = result.dissimilarity[k];
          d = std::max(d, max_abs_difference(&out(t0, pairs[k][0]), &out(t0, pairs[k][1]), t1 - t0));
        }
      }
    }
    // The pairs across blocks, from the whole columns.
#pragma omp for schedule(static)
    for (int k = 0; k < num_pairs; ++k) {
      if (pair_block[k] < 0) {
        result.dissimilarity[k] = max_abs_difference(out.col(pairs[k][0]).data(), out.col(pairs[k][1]).data(), frames);
      }
    }
  }
  return result;
}

}  // namespace armature::kernels
