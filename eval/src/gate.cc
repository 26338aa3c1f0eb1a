// Baseline parsing, aggregation and comparison for the regression gate.
#include "armature/eval/gate.h"

#include "armature/json.h"

#include <cmath>
#include <limits>

namespace armature::eval {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

bool lower_is_better(const std::string& metric) {
  const MetricSpec* spec = find_metric(metric);
  return spec && spec->better == Better::kLower;
}

GateBaseline parse_gate_baseline(const nlohmann::ordered_json& j, const std::string& source) {
  for (const auto& [key, value] : j.items()) {
    if (key != "config" && key != "tolerances" && key != "metrics") {
      throw Error(source + ": unknown key \"" + key + "\" (expected config, tolerances, metrics)");
    }
  }
  GateBaseline b;
  if (!j.contains("config")) throw Error(source + ": missing field \"config\"");
  b.config_json = j["config"];
  b.config = parse_sweep_config(b.config_json, source + ": config");
  b.tolerances = json_field<std::map<std::string, double>>(j, "tolerances", source);
  if (b.tolerances.empty()) throw Error(source + ".tolerances: name at least one metric");
  for (const auto& [metric, tol] : b.tolerances) {
    const MetricSpec* spec = find_metric(metric);
    if (!spec) throw Error(source + ".tolerances: unknown metric \"" + metric + "\"");
    if (spec->better == Better::kNeither) {
      throw Error(source + ".tolerances." + metric + ": a count with no better direction cannot regress");
    }
    if (!(tol >= 0)) throw Error(source + ".tolerances." + metric + ": must be ≥ 0");
  }
  if (j.contains("metrics")) {
    if (!j["metrics"].is_object()) throw Error(source + ".metrics: expected an object");
    for (const auto& [key, values] : j["metrics"].items()) {
      if (!values.is_object()) throw Error(source + ".metrics." + key + ": expected an object");
      for (const auto& [metric, v] : values.items()) {
        if (!v.is_null() && !v.is_number()) throw Error(source + ".metrics." + key + "." + metric + ": expected a number or null");
        b.metrics[key][metric] = v.is_null() ? kNaN : v.get<double>();
      }
    }
  }
  return b;
}

std::map<std::string, std::map<std::string, double>> aggregate(const SweepConfig& config,
                                                               const std::vector<RunResult>& results,
                                                               const std::vector<std::string>& metrics) {
  std::map<std::string, std::map<std::string, std::pair<double, int>>> sums;
  for (const RunResult& r : results) {
    const std::string key = r.method + "/" + config.scenes[r.run.scene].label();
    auto& slot = sums[key];
    for (const std::string& m : metrics) slot[m];  // present even when every value is NaN
    if (!r.error.empty()) continue;
    for (const MetricField& f : flatten(r.metrics)) {
      const std::string& name = f.spec->name;
      if (std::find(metrics.begin(), metrics.end(), name) == metrics.end() || std::isnan(f.value)) continue;
      slot[name].first += f.value;
      ++slot[name].second;
    }
  }
  std::map<std::string, std::map<std::string, double>> out;
  for (const auto& [key, values] : sums) {
    for (const auto& [metric, sum] : values) out[key][metric] = sum.second ? sum.first / sum.second : kNaN;
  }
  return out;
}

std::vector<GateRow> compare(const GateBaseline& b, const std::map<std::string, std::map<std::string, double>>& now) {
  std::vector<GateRow> rows;
  for (const auto& [key, values] : b.metrics) {
    for (const auto& [metric, base] : values) {
      const auto tol = b.tolerances.find(metric);
      if (tol == b.tolerances.end()) continue;
      GateRow row;
      row.key = key;
      row.metric = metric;
      row.baseline = base;
      row.tolerance = tol->second;
      const auto k = now.find(key);
      row.now = k == now.end() || !k->second.count(metric) ? kNaN : k->second.at(metric);
      if (std::isnan(base)) {
        row.regressed = false;
      } else if (std::isnan(row.now)) {
        row.regressed = true;
      } else {
        const double worse = lower_is_better(metric) ? row.now - base : base - row.now;
        row.regressed = worse > row.tolerance + 1e-12;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

nlohmann::ordered_json baseline_to_json(const GateBaseline& b) {
  nlohmann::ordered_json j;
  j["config"] = b.config_json;
  j["tolerances"] = b.tolerances;
  j["metrics"] = nlohmann::ordered_json::object();
  for (const auto& [key, values] : b.metrics) {
    for (const auto& [metric, v] : values) {
      if (std::isnan(v)) {
        j["metrics"][key][metric] = nullptr;
      } else {
        j["metrics"][key][metric] = v;
      }
    }
  }
  return j;
}

}  // namespace armature::eval
