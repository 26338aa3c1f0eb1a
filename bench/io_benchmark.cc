// armature's CSV reader on a 1 000 000-row file, and the peak memory of `armature extract` on
// N = 1000 points × F = 1000 frames.
#include "armature/trajectories_io.h"
#include "bench_data.h"

#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <filesystem>

extern char** environ;

namespace armature::bench {
namespace {

// 1000 points × 1000 frames written once to a temporary file.
const std::string& csv_file() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "armature_bench_1M.csv").string();
    write_trajectories_csv(chain_tracks(1000, 1000), p);
    return p;
  }();
  return path;
}

void BM_ReadCsv(benchmark::State& state) {
  const std::string& path = csv_file();
  for (auto _ : state) benchmark::DoNotOptimize(read_trajectories_csv(path));
  state.SetItemsProcessed(state.iterations() * 1000000);  // rows
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMillisecond)->UseRealTime();

// Runs the command line tool and reports its peak resident set (getrusage of the child).
void BM_ExtractPeakMemory(benchmark::State& state) {
  const std::string& path = csv_file();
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
  state.counters["peak_rss_MB"] = peak_kb / 1024.0;
  std::filesystem::remove(out);
}
BENCHMARK(BM_ExtractPeakMemory)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace armature::bench

BENCHMARK_MAIN();
