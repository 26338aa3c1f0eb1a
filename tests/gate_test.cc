// The regression gate passes on its own baseline and fails on degraded options.
#include "armature/eval/gate.h"

#include "armature/json.h"
#include "cli_run.h"

#include "temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace armature::eval {
namespace {

namespace fs = std::filesystem;

using armature::testing::CliRun;
CliRun run(const std::string& args) { return armature::testing::run_cli(args); }

const char* kBaseline = R"({
  "config": {"name": "g", "frames": 120, "seeds": [1, 2],
             "scenes": [{"scene": "chain"}, {"scene": "two-objects"}],
             "grids": [{"sigma": [0.5], "elastic": [1]}],
             "methods": {"paper": {"paper": true}, "default": {}}},
  "tolerances": {"grouping.misclassification": 0.02, "joints.recall": 0.05, "joints.error_mean": 0.25}})";

class Gate : public armature::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    baseline_ = file("baseline.json", kBaseline);
  }
  std::string baseline_;
};

TEST_F(Gate, PassesOnItsBaselineAndFailsOnDegradedOptions) {
  const CliRun empty = run("gate " + baseline_);
  EXPECT_NE(empty.status, 0);
  EXPECT_NE(empty.output.find("no metrics yet"), std::string::npos) << empty.output;
  ASSERT_EQ(run("gate " + baseline_ + " --update").status, 0);
  const CliRun same = run("gate " + baseline_);
  EXPECT_EQ(same.status, 0) << same.output;
  EXPECT_NE(same.output.find("0 regressed"), std::string::npos) << same.output;
  // ε_r = 0.01 px, not raised with the noise, makes every triangle separating: no parts, no joints.
  const CliRun degraded = run("gate " + baseline_ + " --set eps_r=0.01 --set adaptive_eps_r=false");
  EXPECT_NE(degraded.status, 0) << degraded.output;
  EXPECT_NE(degraded.output.find("REGRESSION"), std::string::npos) << degraded.output;
  EXPECT_NE(degraded.output.find("regressed beyond tolerance"), std::string::npos) << degraded.output;
  // The paper's grouping (MST pyramid, no stage 5b) for every method moves the default method's
  // metrics.
  const CliRun what_if = run("gate " + baseline_ +
                             " --set criterion=mst --set alpha=1 --set min_triangles=1 --set motion_groups=false");
  EXPECT_NE(what_if.output.find("default/"), std::string::npos) << what_if.output;
  EXPECT_NE(run("gate " + baseline_ + " --set eps_r=0.01 --update").status, 0) << "no what-if baselines";
}

TEST(GateLogic, RegressesOnlyBeyondToleranceInTheMetricsDirection) {
  GateBaseline b = parse_gate_baseline(nlohmann::ordered_json::parse(kBaseline), "b");
  b.metrics["m/s"] = {{"grouping.misclassification", 0.10}, {"joints.recall", 0.9}, {"joints.error_mean", 2.0}};
  auto rows = compare(b, {{"m/s", {{"grouping.misclassification", 0.115}, {"joints.recall", 0.86}, {"joints.error_mean", 1.0}}}});
  for (const GateRow& r : rows) EXPECT_FALSE(r.regressed) << r.metric;
  rows = compare(b, {{"m/s", {{"grouping.misclassification", 0.13}, {"joints.recall", 0.80},
                               {"joints.error_mean", std::nan("")}}}});
  for (const GateRow& r : rows) EXPECT_TRUE(r.regressed) << r.metric;
  EXPECT_TRUE(compare(b, {}).at(0).regressed) << "a key that vanished regresses";
}

TEST(GateLogic, BaselineErrorsNameTheField) {
  auto j = nlohmann::ordered_json::parse(kBaseline);
  j["tolerances"]["joints.speed"] = 1;
  EXPECT_THROW(parse_gate_baseline(j, "b"), Error);
  j = nlohmann::ordered_json::parse(kBaseline);
  j["extra"] = 1;
  try {
    parse_gate_baseline(j, "b.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: unknown key \"extra\""), std::string::npos);
  }
}

TEST(GateLogic, TheCommittedBaselineIsValid) {
  const std::string path = std::string(ARMATURE_SOURCE_DIR) + "/results/baseline.json";
  const GateBaseline b = parse_gate_baseline(parse_json(read_text_file(path), path), path);
  EXPECT_FALSE(b.metrics.empty());
  EXPECT_EQ(b.metrics.size(), b.config.methods.size() * b.config.scenes.size());
}

}  // namespace
}  // namespace armature::eval
