// armature's CSV reader on a 1 000 000-row file, and the peak memory and time of `armature
// extract` on N = 1000 points × F = 1000 frames and on dense tracks as current point trackers
// give them (N = 20 000 over F = 300 frames), complete and with a tenth of them incomplete.
#include "armature/trajectories_io.h"
#include "bench_data.h"

#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <string>

extern char** environ;

namespace armature::bench {
namespace {

// `points` × `frames` chain tracks written once to a temporary file; every (100 / incomplete)th
// track, when `incomplete` > 0 percent, is unseen over one interval (a quarter to half of the
// frames, placed by its index), as a tracker loses and finds points.
std::string csv_file(int points, int frames, int incomplete) {
  const std::string p = (std::filesystem::temp_directory_path() /
                         ("armature_bench_" + std::to_string(points) + "x" + std::to_string(frames) + "_" +
                          std::to_string(incomplete) + ".csv"))
                            .string();
  if (std::filesystem::exists(p)) return p;
  Trajectories tracks = chain_tracks(points, frames);
  if (incomplete > 0) {
    tracks.seen.assign(static_cast<size_t>(points) * frames, 1);
    const int every = 100 / incomplete;
    for (int i = 0; i < points; i += every) {
      const int length = frames / 4 + (i / every) % (frames / 4 + 1), start = (i / every * 7) % (frames - length + 1);
      for (int t = start; t < start + length; ++t) {
        tracks.seen[static_cast<size_t>(i) * frames + t] = 0;
        tracks.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
      }
    }
  }
  write_trajectories_csv(tracks, p + ".tmp");
  std::filesystem::rename(p + ".tmp", p);
  return p;
}
const std::string& csv_file() {
  static const std::string path = csv_file(1000, 1000, 0);
  return path;
}

void BM_ReadCsv(benchmark::State& state) {
  const std::string& path = csv_file();
  for (auto _ : state) benchmark::DoNotOptimize(read_trajectories_csv(path));
  state.SetItemsProcessed(state.iterations() * 1000000);  // rows
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMillisecond)->UseRealTime();

// Runs the command line tool and reports its peak resident set (getrusage of the child) beside
// the size of the positions it holds (N × F × 2 doubles); items are point·frames.
void BM_ExtractPeakMemory(benchmark::State& state) {
  const int points = static_cast<int>(state.range(0)), frames = static_cast<int>(state.range(1));
  const std::string path = csv_file(points, frames, static_cast<int>(state.range(2)));
  const std::string out = path + ".model.json";
  long peak_kb = 0;
  for (auto _ : state) {
    const char* argv[] = {ARMATURE_CLI, "extract", path.c_str(), "-o", out.c_str(), nullptr};
    posix_spawn_file_actions_t quiet;
    posix_spawn_file_actions_init(&quiet);
    posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    const int spawned = posix_spawn(&pid, ARMATURE_CLI, &quiet, nullptr, const_cast<char**>(argv), environ);
    posix_spawn_file_actions_destroy(&quiet);
    if (spawned != 0) {
      state.SkipWithError("cannot start armature");
      return;
    }
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError("armature extract failed");
      return;
    }
    peak_kb = std::max(peak_kb, usage.ru_maxrss);
  }
  const double positions_mb = static_cast<double>(points) * frames * 2 * sizeof(double) / (1024.0 * 1024.0);
  state.counters["peak_rss_MB"] = peak_kb / 1024.0;
  state.counters["positions_MB"] = positions_mb;
  state.counters["peak_per_positions"] = peak_kb / 1024.0 / positions_mb;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points) * frames);
  std::filesystem::remove(out);
}
BENCHMARK(BM_ExtractPeakMemory)
    ->ArgNames({"N", "F", "incomplete_pct"})
    ->Args({1000, 1000, 0})
    ->Args({20000, 300, 0})
    ->Args({20000, 300, 10})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
}  // namespace armature::bench

BENCHMARK_MAIN();
