// Benchmarks of the extraction stages at 1 and 2 threads, and the floor: one pass over the input.
//
// Counters: items_per_second counts the stage's natural unit (triangles × frames for the
// pyramid, part pairs × frames for hypotheses, points × frames elsewhere).
#include "armature/extract.h"
#include "armature/filter.h"
#include "armature/hypotheses.h"
#include "armature/orientation.h"
#include "armature/pyramid.h"
#include "armature/triangulate.h"
#include "armature/verify.h"
#include "bench_data.h"

#include <benchmark/benchmark.h>
#include <malloc.h>
#include <omp.h>

#include <map>
#include <memory>
#include <numeric>

namespace armature::bench {
namespace {

// Inputs are made once per size and shared by every benchmark that uses them.
const Trajectories& tracks(int points, int frames) {
  static std::map<std::pair<int, int>, std::unique_ptr<Trajectories>> cache;
  auto& slot = cache[{points, frames}];
  if (!slot) slot = std::make_unique<Trajectories>(chain_tracks(points, frames));
  return *slot;
}

void points_frames_args(benchmark::internal::Benchmark* b) {
  for (int frames : {100, 1000}) {
    for (int points : {250, 1000, 4000}) {
      for (int threads : {1, 2}) b->Args({points, frames, threads});
    }
  }
  b->ArgNames({"N", "F", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

// The floor: every coordinate read once, as fast as this machine reads. Each thread sums a
// contiguous share of the matrix into kSums independent partial sums, so that the pass waits on
// memory, not on a chain of additions (one running sum, as an earlier version had, is bound by
// the adder's latency and took more than twice as long on one thread here).
void BM_StreamInput(benchmark::State& state) {
  const Trajectories& tr = tracks(state.range(0), state.range(1));
  const int threads = state.range(2);
  const double* x = tr.p_image.data()->data();
  const int64_t n = 2 * static_cast<int64_t>(tr.p_image.size());
  constexpr int kSums = 16;
  for (auto _ : state) {
    double total = 0;
#pragma omp parallel num_threads(threads) reduction(+ : total)
    {
      const int64_t begin = n * omp_get_thread_num() / omp_get_num_threads();
      const int64_t end = n * (omp_get_thread_num() + 1) / omp_get_num_threads();
      double sum[kSums] = {};
      int64_t i = begin;
      for (; i + kSums <= end; i += kSums) {
        for (int k = 0; k < kSums; ++k) sum[k] += x[i + k];
      }
      for (; i < end; ++i) sum[0] += x[i];
      for (double s : sum) total += s;
    }
    benchmark::DoNotOptimize(total);
  }
  state.SetItemsProcessed(state.iterations() * tr.p_image.size());
}
BENCHMARK(BM_StreamInput)->Apply(points_frames_args);

void BM_Triangulate(benchmark::State& state) {
  const std::vector<Eigen::Vector2d> p0 = first_frame(tracks(state.range(0), state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(triangulate(p0));
  state.SetItemsProcessed(state.iterations() * p0.size());
}
BENCHMARK(BM_Triangulate)->Apply(points_frames_args);

void BM_Filter(benchmark::State& state) {
  const Trajectories& tr = tracks(state.range(0), state.range(1));
  const Triangulation tri = triangulate(first_frame(tr));
  for (auto _ : state) benchmark::DoNotOptimize(filter_triangles(tr, tri, {}, state.range(2)));
  state.SetItemsProcessed(state.iterations() * tri.num_edges() * tr.num_frames);
}
BENCHMARK(BM_Filter)->Apply(points_frames_args);

void BM_Orientation(benchmark::State& state) {
  const Trajectories& tr = tracks(state.range(0), state.range(1));
  const Triangulation tri = triangulate(first_frame(tr));
  std::vector<int> every(tri.num_triangles());
  std::iota(every.begin(), every.end(), 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(triangle_orientations(tr, tri, every, {}, state.range(2)));
  }
  state.SetItemsProcessed(state.iterations() * tri.num_triangles() * tr.num_frames);
}
BENCHMARK(BM_Orientation)->Apply(points_frames_args);

void BM_Extract(benchmark::State& state) {
  const Trajectories& tr = tracks(state.range(0), state.range(1));
  ExtractOptions options;
  options.num_threads = state.range(2);
  StageTimings sum;
  for (auto _ : state) {
    const Model model = extract(tr, options);
    const StageTimings& s = model.timings;
    for (auto [to, from] : {std::pair{&sum.triangulate, s.triangulate}, {&sum.filter, s.filter},
                            {&sum.orientation, s.orientation}, {&sum.pyramid, s.pyramid},
                            {&sum.parts, s.parts}, {&sum.joints, s.joints}}) {
      *to += from;
    }
  }
  state.SetItemsProcessed(state.iterations() * tr.p_image.size());
  // Where the time goes: milliseconds per extraction in each stage.
  const double n = static_cast<double>(state.iterations());
  state.counters["ms_triangulate"] = 1e3 * sum.triangulate / n;
  state.counters["ms_filter"] = 1e3 * sum.filter / n;
  state.counters["ms_orientation"] = 1e3 * sum.orientation / n;
  state.counters["ms_pyramid"] = 1e3 * sum.pyramid / n;
  state.counters["ms_parts"] = 1e3 * sum.parts / n;
  state.counters["ms_joints"] = 1e3 * sum.joints / n;
}
BENCHMARK(BM_Extract)->Apply(points_frames_args);

// The pyramid over T relevant triangles: base signals of a 6-link chain's triangles.
void BM_Pyramid(benchmark::State& state) {
  const int triangles = state.range(0), frames = state.range(1);
  const Trajectories& tr = tracks(triangles / 2 + 2, frames);
  const Triangulation tri = triangulate(first_frame(tr));
  const FilterResult filter = filter_triangles(tr, tri, {}, 2);
  DualGraph graph = dual_graph(tri, filter);
  TriangleSignals signals = triangle_orientations(tr, tri, graph.triangle_ids, graph.adjacency, 2);
  const PyramidInput in = pyramid_input(std::move(graph), std::move(signals));
  PyramidOptions options;
  for (auto _ : state) {
    // extract() moves its input into the pyramid; the copy made for each iteration is not timed.
    state.PauseTiming();
    PyramidInput copy = in;
    state.ResumeTiming();
    benchmark::DoNotOptimize(build_pyramid(std::move(copy), options, state.range(2)));
  }
  state.SetItemsProcessed(state.iterations() * in.triangle_ids.size() * frames);
  state.counters["T"] = static_cast<double>(in.triangle_ids.size());
}
BENCHMARK(BM_Pyramid)
    ->ArgsProduct({{500, 2000, 8000, 32000}, {100, 1000}, {1, 2}})
    ->ArgNames({"T", "F", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Generation and verification of hypotheses for P parts (every pair of parts).
void BM_Hypotheses(benchmark::State& state) {
  const int count = state.range(0), frames = state.range(1), threads = state.range(2);
  const std::vector<Part> parts = chain_parts(count, frames);
  const HypothesesOptions h;
  const VerifyOptions v;
  for (auto _ : state) {
    benchmark::DoNotOptimize(find_joints(parts, frames, h, v, threads));
  }
  state.SetItemsProcessed(state.iterations() * count * (count - 1) / 2 * frames);
}
BENCHMARK(BM_Hypotheses)
    ->ArgsProduct({{4, 16, 64}, {100, 1000}, {1, 2}})
    ->ArgNames({"P", "F", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace armature::bench

// Freed memory stays with the process (no trimming, no per-block mmap), so that iterations after
// the first reuse pages already faulted in: on these VMs a first touch costs about 15 µs per
// 4 KiB page, which would otherwise dominate every stage (see results/BENCH.md).
int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
