// `armature sweep CONFIG.json [-o DIR]`: run (or resume) an accuracy sweep, write its CSV,
// Markdown summary and plots; `--shard K/N` runs every N-th run; `--merge` joins shard CSVs.
#include "commands.h"
#include "settings_flags.h"

#include "armature/eval/process.h"
#include "armature/eval/sweep_files.h"


#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>


namespace armature::cli {
namespace {

struct SweepArgs {
  std::string config, dir = "results", shard;
  std::vector<std::string> merge;
  std::vector<std::string> only;     // of the config's methods, or all
  std::vector<std::string> methods;  // NAME=JSON, added to them
  int threads = 0;
  bool no_report = false;
};

class Progress {
 public:
  explicit Progress(size_t total) : total_(total), tty_(isatty(STDERR_FILENO)) {}
  void step(size_t done) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done ? elapsed / done * (total_ - done) : 0;
    const int width = 30, filled = total_ ? static_cast<int>(width * done / total_) : width;
    if (!tty_ && done != total_ && done * 20 / total_ == (done - 1) * 20 / total_) return;
    std::fprintf(stderr, "%s[%s%s] %zu/%zu runs, %s elapsed, ETA %s%s", tty_ ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), done, total_,
                 clock(elapsed).c_str(), clock(eta).c_str(), tty_ && done != total_ ? "" : "\n");
  }

 private:
  static std::string clock(double s) {
    char buf[32];
    const long t = static_cast<long>(s + 0.5);
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    return buf;
  }
  size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The report script of an installed tool (PREFIX/bin/armature) is PREFIX/share/armature's; a
// tool run from its build tree reads the sources'.
std::string report_script() {
  std::error_code error;
  const std::filesystem::path tool = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = tool.parent_path().parent_path() / ARMATURE_INSTALLED_REPORT;
    if (std::filesystem::is_regular_file(installed, error)) return installed.string();
  }
  return ARMATURE_SWEEP_REPORT;
}

// The report script, run with an argument vector (no shell: names and paths are never parsed).
void write_report(const std::string& csv, const std::string& dir, const std::string& name) {
  const std::vector<std::string> args = {"/usr/bin/python3", report_script(), csv,
                                         eval::columns_path(csv), dir, name};
  std::cout.flush();
  const eval::ProgramRun r = eval::run_program(args);
  if (!r.error.empty()) throw Error("sweep: the report script " + args[1] + ": " + r.error);
  if (r.status != 0) throw Error("sweep: the report script " + args[1] + " failed on " + csv);
}

// The config's methods as --only picks them, then the user's (--method).
eval::SweepConfig chosen_methods(eval::SweepConfig config, const SweepArgs& args) {
  if (!args.only.empty()) {
    config.methods = only_named(config.methods, args.only, [](const eval::MethodSpec& m) { return m.name; },
                                "--only: " + args.config + " has no method ", "it has");
  }
  for (const std::string& text : args.methods) {
    eval::MethodSpec m = eval::parse_method_flag(text);
    if (std::any_of(config.methods.begin(), config.methods.end(),
                    [&](const eval::MethodSpec& x) { return x.name == m.name; })) {
      throw Error("--method " + m.name + ": the sweep already has a method of that name");
    }
    config.methods.push_back(std::move(m));
  }
  return config;
}

void run_sweep(const SweepArgs& args) {
  const eval::SweepConfig config = chosen_methods(eval::read_sweep_config(args.config), args);
  if (!args.merge.empty()) {
    const std::string csv = eval::merge_sweep_csvs(config, args.dir, args.merge);
    std::cout << "merged " << args.merge.size() << " CSV(s) into " << csv << "\n";
    if (!args.no_report) write_report(csv, args.dir, config.name);
    return;
  }
  const eval::Shard shard = args.shard.empty()       ? eval::Shard{}
                            : args.shard == "auto" ? eval::slurm_array_shard(std::getenv)
                                                   : eval::parse_shard(args.shard);
  std::unique_ptr<Progress> progress;
  const eval::ShardOutcome outcome = eval::run_sweep_shard(
      config, args.dir, shard, args.threads,
      [&](const eval::ShardOutcome& o) {
        std::cerr << config.name << ": " << o.runs << " runs x " << config.methods.size() << " methods";
        if (o.resumed) std::cerr << ", resuming: " << o.resumed << " done";
        std::cerr << ", " << thread_count(args.threads) << " thread(s)\n";
        progress = std::make_unique<Progress>(o.runs - o.resumed);
      },
      [&](size_t done, size_t) { progress->step(done); });
  std::cout << "wrote " << outcome.csv << "\n";
  if (shard.count == 1 && !args.no_report) write_report(outcome.csv, args.dir, config.name);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  const auto [cmd, args] = add_command<SweepArgs>(
      app, "sweep", "Run an accuracy sweep (scenes x noise grid x seeds x methods) on all cores, "
                    "resuming an interrupted one; writes DIR/NAME.csv, DIR/NAME.md and "
                    "DIR/NAME-*.png",
                    run_sweep);
  cmd->add_option("config", args->config, "Sweep config JSON (see eval/include/armature/eval/sweep.h)")->required();
  cmd->add_option("-o,--output", args->dir, "Directory for the CSV, summary and plots")->capture_default_str();
  add_threads_flag(cmd, &args->threads, "the runs (each extraction runs on one)");
  cmd->add_option("--shard", args->shard,
                  "K/N: run only every N-th run, starting with the K-th (1-based); auto: the Slurm array "
                  "task's (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT; eval/slurm/)");
  cmd->add_option("--merge", args->merge, "Join these shard CSVs into DIR/NAME.csv and report");
  cmd->add_flag("--no-report", args->no_report, "Write only the CSV");
  cmd->add_option("--only", args->only, "Run only these of the config's methods, comma-separated")->delimiter(',');
  cmd->add_option("--method", args->methods,
                  "NAME=JSON: a method of your own beside the config's, JSON as its \"methods\" holds it, e.g. "
                  "mine='{\"method\": \"command\", \"command\": [\"python3\", \"mine.py\", \"{tracks}\", "
                  "\"{model}\"]}'; repeatable. A resumed sweep, its shards and --merge take the same --only and --method");
}

}  // namespace armature::cli
