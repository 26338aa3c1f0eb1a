// `armature gate BASELINE.json`: run the baseline's quick sweep and fail on a regression.
#include "commands.h"
#include "settings_flags.h"

#include "armature/eval/gate.h"
#include "armature/json.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace armature::cli {
namespace {

struct GateArgs {
  std::string baseline;
  std::vector<std::string> settings;
  bool update = false;
  int threads = 0;
};

std::string cell(double v) {
  char buf[32];
  if (std::isnan(v)) return "null";
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

void run_gate(const GateArgs& args) {
  eval::GateBaseline baseline =
      eval::parse_gate_baseline(parse_json(read_text_file(args.baseline), args.baseline), args.baseline);
  // --set KEY=VALUE changes every method, e.g. to see what a setting does to the gate.
  for (const std::string& item : args.settings) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw Error("--set expects KEY=VALUE, got '" + item + "'");
    for (eval::MethodSpec& m : baseline.config.methods) {
      eval::apply_method_setting_text(item.substr(0, eq), item.substr(eq + 1), "--set " + item, &m.options);
    }
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<eval::RunResult> results;
  eval::execute_runs(baseline.config, eval::plan_runs(baseline.config), thread_count(args.threads),
                     [&](const std::vector<eval::RunResult>& r) { results.insert(results.end(), r.begin(), r.end()); });
  // Sum in plan order, so that the means do not depend on which thread finished first.
  std::sort(results.begin(), results.end(), [](const eval::RunResult& a, const eval::RunResult& b) {
    return a.run.index < b.run.index || (a.run.index == b.run.index && a.method < b.method);
  });
  std::vector<std::string> gated;
  for (const auto& [metric, tol] : baseline.tolerances) gated.push_back(metric);
  const auto now = eval::aggregate(baseline.config, results, gated);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("gate: %zu extractions in %.1f s\n", results.size(), seconds);

  if (args.update) {
    if (!args.settings.empty()) throw Error("gate: --update with --set would bake a what-if into the baseline");
    baseline.metrics = now;
    write_text_file_atomic(args.baseline, eval::baseline_to_json(baseline).dump(1) + "\n");
    std::printf("gate: wrote the new baseline to %s\n", args.baseline.c_str());
    return;
  }
  if (baseline.metrics.empty()) throw Error(args.baseline + ": no metrics yet; run with --update once");
  const std::vector<eval::GateRow> rows = eval::compare(baseline, now);
  int regressions = 0, moved = 0;
  std::printf("%-28s %-28s %10s %10s %10s %9s  %s\n", "method/scene", "metric", "baseline", "now", "delta",
              "tolerance", "");
  for (const eval::GateRow& r : rows) {
    const bool same = (std::isnan(r.baseline) && std::isnan(r.now)) || std::abs(r.now - r.baseline) < 1e-12;
    if (same && !r.regressed) continue;
    ++moved;
    regressions += r.regressed;
    std::printf("%-28s %-28s %10s %10s %10s %9s  %s\n", r.key.c_str(), r.metric.c_str(), cell(r.baseline).c_str(),
                cell(r.now).c_str(), cell(r.now - r.baseline).c_str(), cell(r.tolerance).c_str(),
                r.regressed ? "REGRESSION" : (eval::lower_is_better(r.metric) == (r.now < r.baseline) ? "better" : "worse, within tolerance"));
  }
  std::printf("gate: %zu metrics compared, %d moved, %d regressed\n", rows.size(), moved, regressions);
  if (regressions) throw Error("gate: " + std::to_string(regressions) + " metric(s) regressed beyond tolerance");
}

}  // namespace

void add_gate_command(CLI::App& app) {
  const auto [cmd, args] = add_command<GateArgs>(
      app, "gate", "Run the baseline's fixed quick sweep and compare each aggregated metric with "
                   "the baseline within its tolerance; exit 1 on a regression",
                   run_gate);
  cmd->add_option("baseline", args->baseline, "Baseline JSON (config, tolerances, metrics)")->required();
  cmd->add_option("--set", args->settings,
                  "KEY=VALUE: a setting of `armature extract` (its flag without dashes, e.g. eps_r=10) "
                  "applied to every method (repeatable)");
  cmd->add_flag("--update", args->update, "Write the measured metrics as the new baseline");
  add_threads_flag(cmd, &args->threads, "the runs");
}

}  // namespace armature::cli
