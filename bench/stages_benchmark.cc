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

#include <map>
#include <memory>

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

void BM_StreamInput(benchmark::State& state) {
  const Trajectories& tr = tracks(state.range(0), state.range(1));
  for (auto _ : state) {
    double sum = 0;
    for (const Eigen::Vector2d& p : tr.p_image) sum += p.x() + p.y();
    benchmark::DoNotOptimize(sum);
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
  for (auto _ : state) {
    benchmark::DoNotOptimize(triangle_orientations(tri, edge_orientations(tr, tri, state.range(2)), state.range(2)));
  }
  state.SetItemsProcessed(state.iterations() * tri.num_edges() * tr.num_frames);
}
BENCHMARK(BM_Orientation)->Apply(points_frames_args);

void BM_Extract(benchmark::State& state) {
  const Trajectories& tr = tracks(state.range(0), state.range(1));
  ExtractOptions options;
  options.num_threads = state.range(2);
  for (auto _ : state) benchmark::DoNotOptimize(extract(tr, options));
  state.SetItemsProcessed(state.iterations() * tr.p_image.size());
}
BENCHMARK(BM_Extract)->Apply(points_frames_args);

// The pyramid over T relevant triangles: base signals of a 6-link chain's triangles.
void BM_Pyramid(benchmark::State& state) {
  const int triangles = state.range(0), frames = state.range(1);
  const Trajectories& tr = tracks(triangles / 2 + 2, frames);
  const Triangulation tri = triangulate(first_frame(tr));
  const FilterResult filter = filter_triangles(tr, tri, {}, 2);
  const PyramidInput in =
      dual_graph(tri, filter, triangle_orientations(tri, edge_orientations(tr, tri, 2), 2));
  PyramidOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(build_pyramid(in, options, state.range(2)));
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
    benchmark::DoNotOptimize(verify_hypotheses(parts, generate_hypotheses(parts, frames, h, threads), v, threads));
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

BENCHMARK_MAIN();
