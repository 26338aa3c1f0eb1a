// Resuming, sharding and merging sweep CSVs.
#include "armature/eval/sweep_files.h"

#include "armature/json.h"

#include <dlfcn.h>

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

std::string build_id() {
  static const std::string id = [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&build_id), &info) == 0 || info.dli_fname == nullptr) {
      throw Error("build_id: cannot find the file this code was loaded from");
    }
    // dli_fname is argv[0] for the executable itself, which may be a bare name on the PATH.
    const std::string file = fs::exists(info.dli_fname) ? info.dli_fname : "/proc/self/exe";
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error("build_id: cannot read " + file);
    uint64_t h = 1469598103934665603ull;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      for (std::streamsize k = 0; k < in.gcount(); ++k) h = (h ^ static_cast<unsigned char>(buffer[k])) * 1099511628211ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return std::string(hex);
  }();
  return id;
}

namespace {

// The build recorded beside `csv` (its columns.json), or "" when there is none.
std::string recorded_build(const std::string& csv) {
  const std::string columns = columns_path(csv);
  if (!fs::exists(columns)) return "";
  const Json j = parse_json(read_text_file(columns), columns);
  return j.is_object() && j.contains("build") && j["build"].is_string() ? j["build"].get<std::string>() : "";
}

// Throws unless `csv` was written by the build `build`.
void require_build(const std::string& csv, const std::string& build, const std::string& what) {
  const std::string recorded = recorded_build(csv);
  if (!recorded.empty() && recorded == build) return;
  throw Error(columns_path(csv) + ": " +
              (recorded.empty() ? "records no build" : "written by build " + recorded) + ", not by build " +
              build + " " + what + "; its rows are another build's numbers: move " + csv +
              " away to start afresh");
}

// The CSV, then its columns.json.
void write_csv(const std::string& csv, const std::string& text, const std::string& build) {
  write_text_file_atomic(csv, text);
  nlohmann::ordered_json columns;
  columns["build"] = build;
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
  if (fs::exists(outcome.csv)) {
    require_build(outcome.csv, build_id(), "(this one)");
    rows = read_csv_rows(outcome.csv, config, plan);
  }
  std::vector<Run> todo;
  for (const Run& r : mine) {
    bool complete = true;
    for (const MethodSpec& m : config.methods) complete = complete && rows.count(row_key(r.index, m.name));
    if (!complete) todo.push_back(r);
  }
  outcome.resumed = mine.size() - todo.size();
  started(outcome);
  // Rewritten from the rows read, so that a cut last row is gone before rows are appended.
  write_csv(outcome.csv, sorted_csv(config, plan, rows), build_id());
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
  write_csv(outcome.csv, sorted_csv(config, plan, rows), build_id());
  return outcome;
}

std::string merge_sweep_csvs(const SweepConfig& config, const std::string& dir,
                             const std::vector<std::string>& parts) {
  create_directory(dir);
  const std::vector<Run> plan = plan_runs(config);
  CsvRows rows;
  // The shards' own build, which need not be the merging one's (a login node may have another).
  const std::string build = parts.empty() ? build_id() : recorded_build(parts.front());
  for (const std::string& part : parts) {
    require_build(part, build, "(that of " + parts.front() + ")");
    for (auto& [key, row] : read_csv_rows(part, config, plan)) rows.emplace(key, row);
  }
  const std::string csv = sweep_csv_path(dir, config, {});
  write_csv(csv, sorted_csv(config, plan, rows), build);
  const size_t expected = plan.size() * config.methods.size();
  if (rows.size() != expected) {
    throw Error("sweep --merge: " + std::to_string(expected - rows.size()) + " of " +
                std::to_string(expected) + " rows are missing in " + csv);
  }
  return csv;
}

}  // namespace armature::eval
