// `armature sweep CONFIG.json [-o DIR]`: run (or resume) an accuracy sweep, write its CSV,
// Markdown summary and plots; `--shard K/N` runs every N-th run; `--merge` joins shard CSVs.
#include "commands.h"

#include "armature/eval/sweep.h"
#include "armature/io.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

namespace armature::cli {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string config, dir = "results", shard;
  std::vector<std::string> merge;
  int jobs = 1;
  bool no_report = false;
};

// Existing rows of a sweep CSV by key, checked against the plan.
std::map<std::string, std::string> read_rows(const std::string& path, const eval::SweepConfig& config,
                                             const std::vector<eval::Run>& runs) {
  std::map<std::string, std::string> rows;
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open for reading");
  std::string line;
  size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) {
      if (line != eval::csv_header()) {
        throw Error(path + ":1: the columns differ from this version's sweep CSV; move the file away to start afresh");
      }
      continue;
    }
    if (line.empty()) continue;
    const size_t c1 = line.find(','), c2 = line.find(',', c1 + 1);
    int run = -1;
    try {
      run = std::stoi(line.substr(0, c1));
    } catch (const std::exception&) {
    }
    if (c1 == std::string::npos || c2 == std::string::npos || run < 0 || run >= static_cast<int>(runs.size())) {
      throw Error(path + ":" + std::to_string(number) + ": not a row of this sweep (run index out of range)");
    }
    const std::string method = line.substr(c1 + 1, c2 - c1 - 1);
    const std::string prefix = eval::csv_run_prefix(config, runs[run], method);
    if (line.compare(0, prefix.size(), prefix) != 0) {
      throw Error(path + ":" + std::to_string(number) + ": run " + std::to_string(run) +
                  " does not match this config (expected it to start '" + prefix + "')");
    }
    rows[eval::row_key(run, method)] = line;
  }
  return rows;
}

class Progress {
 public:
  Progress(size_t total) : total_(total), tty_(isatty(STDERR_FILENO)) {}
  void step() {
    ++done_;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done_ ? elapsed / done_ * (total_ - done_) : 0;
    const int width = 30, filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    if (!tty_ && done_ != total_ && done_ * 20 / total_ == (done_ - 1) * 20 / total_) return;
    std::fprintf(stderr, "%s[%s%s] %zu/%zu runs, %s elapsed, ETA %s%s", tty_ ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), done_, total_,
                 clock(elapsed).c_str(), clock(eta).c_str(), tty_ && done_ != total_ ? "" : "\n");
  }

 private:
  static std::string clock(double s) {
    char buf[32];
    const long t = static_cast<long>(s + 0.5);
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    return buf;
  }
  size_t total_, done_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Every row of the plan, in run then method order.
std::string sorted_csv(const eval::SweepConfig& config, const std::vector<eval::Run>& runs,
                       const std::map<std::string, std::string>& rows) {
  std::string out = eval::csv_header() + "\n";
  for (const eval::Run& run : runs) {
    for (const eval::MethodSpec& m : config.methods) {
      const auto it = rows.find(eval::row_key(run.index, m.name));
      if (it != rows.end()) out += it->second + "\n";
    }
  }
  return out;
}

void write_report(const std::string& csv, const std::string& dir, const std::string& name) {
  const std::string command = std::string("/usr/bin/python3 '") + ARMATURE_SWEEP_REPORT + "' '" + csv + "' '" +
                              dir + "' '" + name + "'";
  std::cout.flush();
  if (std::system(command.c_str()) != 0) throw Error("sweep: the report script failed: " + command);
}

void run_sweep(const SweepArgs& args) {
  const eval::SweepConfig config = eval::read_sweep_config(args.config);
  const std::vector<eval::Run> plan = eval::plan_runs(config);
  std::error_code ec;
  fs::create_directories(args.dir, ec);
  if (ec) throw Error(args.dir + ": cannot create the directory: " + ec.message());
  const std::string csv = (fs::path(args.dir) / (config.name + ".csv")).string();

  if (!args.merge.empty()) {
    std::map<std::string, std::string> rows;
    for (const std::string& part : args.merge) {
      for (auto& [key, row] : read_rows(part, config, plan)) rows.emplace(key, row);
    }
    write_text_file_atomic(csv, sorted_csv(config, plan, rows));
    const size_t expected = plan.size() * config.methods.size();
    std::cout << "merged " << args.merge.size() << " CSV(s): " << rows.size() << " of " << expected
              << " rows into " << csv << "\n";
    if (rows.size() != expected) throw Error("sweep --merge: " + std::to_string(expected - rows.size()) + " rows are missing");
    if (!args.no_report) write_report(csv, args.dir, config.name);
    return;
  }

  int shard = 1, shards = 1;
  std::string out = csv;
  if (!args.shard.empty()) {
    if (std::sscanf(args.shard.c_str(), "%d/%d", &shard, &shards) != 2 || shards < 1 || shard < 1 || shard > shards) {
      throw Error("--shard expects K/N with 1 <= K <= N, got '" + args.shard + "'");
    }
    out = (fs::path(args.dir) / (config.name + ".shard-" + std::to_string(shard) + "-of-" +
                                 std::to_string(shards) + ".csv")).string();
  }
  std::vector<eval::Run> mine;
  for (const eval::Run& r : plan) {
    if (r.index % shards == shard - 1) mine.push_back(r);
  }
  std::map<std::string, std::string> rows;
  if (fs::exists(out)) rows = read_rows(out, config, plan);
  std::vector<eval::Run> todo;
  for (const eval::Run& r : mine) {
    bool complete = true;
    for (const eval::MethodSpec& m : config.methods) complete = complete && rows.count(eval::row_key(r.index, m.name));
    if (!complete) todo.push_back(r);
  }
  std::cerr << config.name << ": " << mine.size() << " runs x " << config.methods.size() << " methods";
  if (todo.size() < mine.size()) std::cerr << ", resuming: " << mine.size() - todo.size() << " done";
  std::cerr << ", " << args.jobs << " thread(s)\n";
  if (!fs::exists(out)) write_text_file_atomic(out, eval::csv_header() + "\n");
  {
    std::ofstream append(out, std::ios::app);
    Progress progress(todo.size());
    eval::execute_runs(config, todo, args.jobs, [&](const std::vector<eval::RunResult>& results) {
      for (const eval::RunResult& r : results) {
        const std::string row = eval::csv_row(config, r);
        append << row << "\n";
        rows[eval::row_key(r.run.index, r.method)] = row;
      }
      append.flush();
      progress.step();
    });
  }
  // Rows were appended as runs finished; sort them so the file does not depend on threads.
  write_text_file_atomic(out, sorted_csv(config, plan, rows));
  std::cout << "wrote " << out << "\n";
  if (shards == 1 && !args.no_report) write_report(out, args.dir, config.name);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run an accuracy sweep (scenes x noise grid x seeds x methods) on all cores, "
               "resuming an interrupted one; writes DIR/NAME.csv, DIR/NAME.md and DIR/NAME-*.png");
  cmd->add_option("config", args->config, "Sweep config JSON (see eval/include/armature/eval/sweep.h)")->required();
  cmd->add_option("-o,--output", args->dir, "Directory for the CSV, summary and plots")->capture_default_str();
  add_jobs_option(cmd, &args->jobs);
  cmd->add_option("--shard", args->shard, "K/N: run only every N-th run, starting with the K-th (1-based)");
  cmd->add_option("--merge", args->merge, "Join these shard CSVs into DIR/NAME.csv and report");
  cmd->add_flag("--no-report", args->no_report, "Write only the CSV");
  cmd->callback([args] { run_sweep(*args); });
}

}  // namespace armature::cli
