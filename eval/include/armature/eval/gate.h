// The regression gate: a fixed quick sweep whose aggregated metrics are compared with a
// committed baseline.
//
// Baseline JSON: {"config": <sweep config>, "tolerances": {"<metric>": t, ...},
//                 "metrics": {"<method>/<scene>": {"<metric>": value or null, ...}, ...}}
// A metric is the mean over the scene's runs (NaN values left out; null when all are NaN).
// It regresses when it is worse than the baseline by more than its tolerance, in its own
// direction (misclassification and errors: lower is better; recall and precision: higher), or
// when it was defined and is now null.
#pragma once

#include "armature/eval/sweep.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace armature::eval {

struct GateRow {
  std::string key, metric;  // "<method>/<scene>", metric name
  double baseline = 0, now = 0, tolerance = 0;
  bool regressed = false;
};

struct GateBaseline {
  nlohmann::ordered_json config_json;
  SweepConfig config;
  std::map<std::string, double> tolerances;                      // metric -> tolerance
  std::map<std::string, std::map<std::string, double>> metrics;  // key -> metric -> value (NaN: null)
};

// Throws Error naming `source` and the field.
GateBaseline parse_gate_baseline(const nlohmann::ordered_json& j, const std::string& source);

// Means per "<method>/<scene>" of the gated metrics over the results.
std::map<std::string, std::map<std::string, double>> aggregate(const SweepConfig& config,
                                                               const std::vector<RunResult>& results,
                                                               const std::vector<std::string>& metrics);

// One row per (key, gated metric) of the baseline.
std::vector<GateRow> compare(const GateBaseline& baseline,
                             const std::map<std::string, std::map<std::string, double>>& now);

// True when lower values of `metric` are better.
bool lower_is_better(const std::string& metric);

nlohmann::ordered_json baseline_to_json(const GateBaseline& baseline);

}  // namespace armature::eval
