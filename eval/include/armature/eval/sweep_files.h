// A sweep's CSV on disk: one row per (run, method), appended as runs finish so that an
// interrupted sweep resumes where it stopped; shards of the plan for several machines
// (every N-th run), and the merge of their CSVs.
//
// A resumed or merged CSV must have this version's header, and each row must begin with what
// the config says of its run (csv_run_prefix); anything else is an error naming the file and
// line. The finished file lists the rows in plan order, whatever the order they finished in.
#pragma once

#include "armature/eval/sweep.h"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace armature::eval {

// Shard K of N (1-based): the runs whose index is K − 1 modulo N. {1, 1} is the whole plan.
struct Shard {
  int index = 1, count = 1;
};
// "K/N" with 1 ≤ K ≤ N; throws Error otherwise.
Shard parse_shard(const std::string& text);
// The shard of a Slurm array task: K = SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN + 1 (the
// minimum 0 when not set) of N = SLURM_ARRAY_TASK_COUNT, read through `env` (std::getenv, or a
// test's). Throws Error, naming the variable, outside an array job or on values out of range.
Shard slurm_array_shard(const std::function<const char*(const char*)>& env);
std::vector<Run> shard_runs(const std::vector<Run>& plan, Shard shard);
// DIR/NAME.csv for the whole plan, DIR/NAME.shard-K-of-N.csv for a shard.
std::string sweep_csv_path(const std::string& dir, const SweepConfig& config, Shard shard);
// Beside each CSV, X.columns.json describes its columns: {"settings": [keys], "metrics":
// metric_table_to_json()}; the report script reads the metrics' labels, units and directions
// from it. Written with every CSV, with "build": build_id().
std::string columns_path(const std::string& csv);
// The identity of the code that runs: FNV-1a (64 bits, hex) of the file that holds it (the
// executable, or the shared library the sweep code is in). A CSV resumes, and shards merge, only
// under the build that wrote them: rows of another build are another method's numbers, and a
// resumed sweep would mix them in silently.
std::string build_id();

// Rows by row_key.
using CsvRows = std::map<std::string, std::string>;
// The rows of an existing sweep CSV, checked against the config and plan.
CsvRows read_csv_rows(const std::string& path, const SweepConfig& config, const std::vector<Run>& plan);
// Every row of `rows` that belongs to the plan, in run then method order, after the header.
std::string sorted_csv(const SweepConfig& config, const std::vector<Run>& plan, const CsvRows& rows);

struct ShardOutcome {
  std::string csv;          // the file written
  size_t runs = 0;          // runs of the shard
  size_t resumed = 0;       // of them, found complete in an existing CSV
};

// Runs the shard's runs that its CSV does not hold yet on `threads` threads (0: every core),
// appending rows as runs finish, then rewrites the CSV sorted. `progress(done, total)` is called
// after each run, never concurrently; `started(outcome)` once before the first run.
ShardOutcome run_sweep_shard(const SweepConfig& config, const std::string& dir, Shard shard,
                             int threads, const std::function<void(const ShardOutcome&)>& started,
                             const std::function<void(size_t, size_t)>& progress);

// Joins the rows of shard CSVs into DIR/NAME.csv; returns its path. Throws Error (after writing
// what there is) when rows of the plan are missing.
std::string merge_sweep_csvs(const SweepConfig& config, const std::string& dir,
                             const std::vector<std::string>& parts);

}  // namespace armature::eval
