// Resuming, sharding and merging sweep CSVs.
#include "armature/eval/sweep_files.h"

#include "armature/json.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace armature::eval {

namespace fs = std::filesystem;

Shard parse_shard(const std::string& text) {
  Shard s;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &s.index, &s.count, &tail) != 2 || s.count < 1 ||
      s.index < 1 || s.index > s.count) {
    throw Error("--shard expects K/N with 1 <= K <= N, got '" + text + "'");
  }
  return s;
}

Shard slurm_array_shard(const std::function<const char*(const char*)>& env) {
  auto integer = [&env](const char* name, bool required, long fallback) {
    const char* text = env(name);
    if (text == nullptr || *text == 0) {
      if (required) throw Error(std::string("--shard auto: ") + name + " is not set (not a Slurm array job)");
      return fallback;
    }
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text, &end, 10);
    if (errno != 0 || *end != 0 || v < 0 || v > 1000000) {
      throw Error(std::string("--shard auto: ") + name + " must be an integer in [0, 10^6], got '" + text + "'");
    }
    return v;
  };
  const long id = integer("SLURM_ARRAY_TASK_ID", true, 0);
  const long count = integer("SLURM_ARRAY_TASK_COUNT", true, 0);
  const long first = integer("SLURM_ARRAY_TASK_MIN", false, 0);
  if (count < 1 || id < first || id - first >= count) {
    throw Error("--shard auto: task " + std::to_string(id) + " is not among the " + std::to_string(count) +
                " tasks from " + std::to_string(first) + " (submit a dense array, e.g. --array=1-" +
                std::to_string(std::max(1L, count)) + ")");
  }
  return {static_cast<int>(id - first + 1), static_cast<int>(count)};
}

std::vector<Run> shard_runs(const std::vector<Run>& plan, Shard shard) {
  std::vector<Run> mine;
  for (const Run& r : plan) {
    if (r.index % shard.count == shard.index - 1) mine.push_back(r);
  }
  return mine;
}

std::string sweep_csv_path(const std::string& dir, const SweepConfig& config, Shard shard) {
  if (shard.count == 1) return (fs::path(dir) / (config.name + ".csv")).string();
  return (fs::path(dir) / (config.name + ".shard-" + std::to_string(shard.index) + "-of-" +
                           std::to_string(shard.count) + ".csv"))
      .string();
}

CsvRows read_csv_rows(const std::string& path, const SweepConfig& config, const std::vector<Run>& plan) {
  CsvRows rows;
  const std::string text = read_text_file(path);
  const std::string header = csv_header();
  const size_t fields = static_cast<size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  size_t number = 0;
  for (size_t start = 0; start < text.size();) {
    const size_t end = text.find('\n', start);
    const bool terminated = end != std::string::npos;
    const std::string line = text.substr(start, terminated ? end - start : std::string::npos);
    start = terminated ? end + 1 : text.size();
    ++number;
    if (number == 1) {
      if (line != header) {
        throw Error(path + ":1: the columns differ from this version's sweep CSV; move the file away to start afresh");
      }
      continue;
    }
    if (line.empty()) continue;
    // A row is whole when it has every field and its line ends: the last row of an interrupted
    // sweep may be cut anywhere, and is redone; a bad row anywhere else is an error.
    const size_t count = static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (count != fields || !terminated) {
      if (start >= text.size()) break;
      throw Error(path + ":" + std::to_string(number) + ": a row of " + std::to_string(count) + " fields, expected " +
                  std::to_string(fields));
    }
    const size_t c1 = line.find(','), c2 = line.find(',', c1 + 1);
    int run = -1;
    try {
      run = std::stoi(line.substr(0, c1));
    } catch (const std::exception&) {
    }
    if (c1 == std::string::npos || c2 == std::string::npos || run < 0 || run >= static_cast<int>(plan.size())) {
      throw Error(path + ":" + std::to_string(number) + ": not a row of this sweep (run index out of range)");
    }
    const std::string method = line.substr(c1 + 1, c2 - c1 - 1);
    const std::string prefix = csv_run_prefix(config, plan[run], method);
    if (line.compare(0, prefix.size(), prefix) != 0) {
      throw Error(path + ":" + std::to_string(number) + ": run " + std::to_string(run) +
                  " does not match this config (expected it to start '" + prefix + "')");
    }
    rows[row_key(run, method)] = line;
  }
  return rows;
}

std::string sorted_csv(const SweepConfig& config, const std::vector<Run>& plan, const CsvRows& rows) {
  std::string out = csv_header() + "\n";
  for (const Run& run : plan) {
    for (const MethodSpec& m : config.methods) {
      const auto it = rows.find(row_key(run.index, m.name));
      if (it != rows.end()) out += it->second + "\n";
    }
  }
  return out;
}

std::string columns_path(const std::string& csv) {
  return (fs::path(csv).replace_extension(".columns.json")).string();
}

namespace {

// The CSV, then its columns.json.
void write_csv(const std::string& csv, const std::string& text) {
  write_text_file_atomic(csv, text);
  nlohmann::ordered_json columns;
  columns["axes"] = synth_axes();
  columns["settings"] = result_keys(extract_settings());
  columns["metrics"] = metric_table_to_json();
  write_text_file_atomic(columns_path(csv), columns.dump(1) + "\n");
}

void create_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the directory: " + ec.message());
}

}  // namespace

ShardOutcome run_sweep_shard(const SweepConfig& config, const std::string& dir, Shard shard, int threads,
                             const std::function<void(const ShardOutcome&)>& started,
                             const std::function<void(size_t, size_t)>& progress) {
  create_directory(dir);
  const std::vector<Run> plan = plan_runs(config);
  const std::vector<Run> mine = shard_runs(plan, shard);
  ShardOutcome outcome;
  outcome.csv = sweep_csv_path(dir, config, shard);
  outcome.runs = mine.size();
  CsvRows rows;
  if (fs::exists(outcome.csv)) rows = read_csv_rows(outcome.csv, config, plan);
  std::vector<Run> todo;
  for (const Run& r : mine) {
    bool complete = true;
    for (const MethodSpec& m : config.methods) complete = complete && rows.count(row_key(r.index, m.name));
    if (!complete) todo.push_back(r);
  }
  outcome.resumed = mine.size() - todo.size();
  started(outcome);
  // Rewritten from the rows read, so that a cut last row is gone before rows are appended.
  write_csv(outcome.csv, sorted_csv(config, plan, rows));
  {
    std::ofstream append(outcome.csv, std::ios::app);
    size_t done = 0;
    execute_runs(config, todo, thread_count(threads), [&](const std::vector<RunResult>& results) {
      for (const RunResult& r : results) {
        const std::string row = csv_row(config, r);
        append << row << "\n";
        rows[row_key(r.run.index, r.method)] = row;
      }
      append.flush();
      progress(++done, todo.size());
    });
  }
  write_csv(outcome.csv, sorted_csv(config, plan, rows));
  return outcome;
}

std::string merge_sweep_csvs(const SweepConfig& config, const std::string& dir,
                             const std::vector<std::string>& parts) {
  create_directory(dir);
  const std::vector<Run> plan = plan_runs(config);
  CsvRows rows;
  for (const std::string& part : parts) {
    for (auto& [key, row] : read_csv_rows(part, config, plan)) rows.emplace(key, row);
  }
  const std::string csv = sweep_csv_path(dir, config, {});
  write_csv(csv, sorted_csv(config, plan, rows));
  const size_t expected = plan.size() * config.methods.size();
  if (rows.size() != expected) {
    throw Error("sweep --merge: " + std::to_string(expected - rows.size()) + " of " +
                std::to_string(expected) + " rows are missing in " + csv);
  }
  return csv;
}

}  // namespace armature::eval
