// Sweep configs, plans, thread-independence, resume, shards and merge.
#include "armature/eval/sweep.h"
#include "armature/eval/sweep_files.h"

#include "armature/json.h"
#include "cli_run.h"

#include "temp_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>

#include <unistd.h>

#include <filesystem>

namespace armature::eval {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json small_config() {
  return nlohmann::ordered_json::parse(R"({
    "name": "t", "frames": 60, "seeds": [1, 2],
    "scenes": [{"scene": "chain", "params": {"links": 2}}, {"scene": "finger"}],
    "grids": [{"sigma": [0, 0.5], "elastic": [1]}, {"sigma": [0.5], "elastic": [1, 2]}],
    "methods": {"paper": {"paper": true}, "default": {}}})");
}

void expect_config_error(nlohmann::ordered_json j, const std::string& needle) {
  try {
    parse_sweep_config(j, "c.json");
    FAIL() << "expected an error containing " << needle;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SweepConfig, PlansScenesTimesUniqueNoiseTimesSeeds) {
  const SweepConfig c = parse_sweep_config(small_config(), "c.json");
  EXPECT_EQ(c.noise.size(), 3u);  // (0,1), (0.5,1), (0.5,2): (0.5,1) once
  EXPECT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[0].options.pyramid.criterion, MergeCriterion::kMstContrast);
  EXPECT_EQ(c.methods[1].options.pyramid.criterion, MergeCriterion::kPartSignal);
  const std::vector<eval::Run> runs = plan_runs(c);
  ASSERT_EQ(runs.size(), 2u * 3 * 2);
  for (size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].index, static_cast<int>(i));
  EXPECT_EQ(runs[0].scene, 0);
  EXPECT_EQ(runs[6].scene, 1);
  EXPECT_EQ(runs[1].seed, 2u);
  EXPECT_EQ(c.scenes[0].label(), "chain(links=2)");
}

TEST(SweepConfig, AxesAreSynthAndMethodSettingsWithTheirDefaults) {
  auto j = small_config();
  j["grids"] = nlohmann::ordered_json::parse(
      R"([{"density": [2, 30], "spacing": [1.5], "frames": [30]}, {"amplitude": [0.5, 2], "eps_r": [10]}])");
  const SweepConfig c = parse_sweep_config(j, "c.json");
  ASSERT_EQ(c.noise.size(), 4u);
  EXPECT_EQ(c.noise[0].data.features.density, 2);
  EXPECT_EQ(c.noise[1].data.features.density, 30);
  EXPECT_EQ(c.noise[1].data.features.spacing, 1.5);
  EXPECT_EQ(c.noise[1].data.frames, 30);
  EXPECT_EQ(c.noise[1].data.simulation.amplitude, 1);  // synth's default
  EXPECT_EQ(c.noise[1].data.features.sigma, 0);  // a noise axis left out is 0
  EXPECT_EQ(c.noise[2].data.frames, 60);  // the config's
  EXPECT_EQ(c.noise[2].data.features.density, synth::FeatureOptions{}.density);
  EXPECT_EQ(c.noise[3].data.simulation.amplitude, 2);
  // A method axis applies to every extracting method on top of its own settings.
  const std::vector<eval::Run> runs = plan_runs(c);
  const eval::Run& run = runs[3 * 2];  // scene 0, point 3, seed 1
  EXPECT_EQ(run.noise.data.simulation.amplitude, 2);
  for (const MethodSpec& m : c.methods) EXPECT_EQ(method_options(m, run).filter.max_length_variation, 10);
  EXPECT_EQ(method_options(c.methods[0], run).pyramid.criterion, MergeCriterion::kMstContrast);
  EXPECT_EQ(method_options(c.methods[0], runs[0]).filter.max_length_variation, 15);
  // The row says what the run was.
  const std::string prefix = csv_run_prefix(c, runs[2], "paper");
  EXPECT_EQ(prefix, "2,paper,chain(links=2),1,30,0,0,0,0,30,1.5,1,0,0,synth");  // ..., amplitude, dropout, life, tracker
}

TEST(SweepConfig, RejectsUnknownKeysAndBadValues) {
  auto j = small_config();
  j["colour"] = "red";
  expect_config_error(j, "c.json: unknown key \"colour\"");
  j = small_config();
  j["grids"][0]["jitter"] = {1};
  expect_config_error(j, "grids[0]: unknown axis \"jitter\" (expected one of: frames, sigma");
  j = small_config();
  j["grids"][0]["tracker"] = {"sift"};
  expect_config_error(j, "grids[0].tracker: expected \"synth\" (the simulator's tracks) or \"klt\"");
  j = small_config();
  j["grids"][0]["amplitude"] = {0};
  expect_config_error(j, "grids[0]: amplitude: must be in [0.05, 4], got 0");
  j = small_config();
  j["grids"][0]["frames"] = {1};
  expect_config_error(j, "grids[0]: frames: must be in [2, 100000], got 1");
  j = small_config();
  j["grids"][0]["eps_r"] = {-2};
  expect_config_error(j, "grids[0]: eps_r: must be in (0, inf), got -2");
  j = small_config();
  j["grids"][0]["density"] = nlohmann::ordered_json::array();
  expect_config_error(j, "grids[0].density: expected an array of at least one value");
  j = small_config();
  j["grids"][0]["sigma"] = {-1};
  expect_config_error(j, "grids[0]: sigma: must be in [0, 50], got -1");
  j = small_config();
  j["grids"][0]["sliding"] = {1.5};
  expect_config_error(j, "grids[0]: sliding: expected an integer");
  j = small_config();
  j["scenes"][0]["scene"] = "octopus";
  expect_config_error(j, "scenes[0]: unknown scene 'octopus'");
  j = small_config();
  j["scenes"][0]["params"]["links"] = 20;
  expect_config_error(j, "parameter links must be");
  j = small_config();
  j["methods"]["default"]["eps_q"] = 1;
  expect_config_error(j, "methods.default: unknown setting \"eps_q\"");
  j = small_config();
  j["methods"]["default"]["eps_a"] = 7;
  expect_config_error(j, "eps_a");
  j = small_config();
  j["methods"]["with, comma"] = nlohmann::ordered_json::object();
  expect_config_error(j, "without commas");
  j = small_config();
  j["seeds"] = nlohmann::ordered_json::array();
  expect_config_error(j, "seeds: needs at least one seed");
  j = small_config();
  j["seeds"] = {1, -1};
  expect_config_error(j, "c.json.seeds: seed: must be in [0, 18446744073709551616), got -1");
  j = small_config();
  j["seeds"] = {18446744073709551615ull};  // the largest seed, exactly
  EXPECT_EQ(parse_sweep_config(j, "c.json").seeds, std::vector<uint64_t>{18446744073709551615ull});
  j = small_config();
  j["frames"] = 40.9;
  expect_config_error(j, "c.json: frames: expected an integer in [2, 100000], got 40.9");
  for (const char* name : {"", ".hidden", "/tmp/x", "../up", "x'; touch PWNED; echo '"}) {
    j = small_config();
    j["name"] = name;
    expect_config_error(j, "c.json.name: must be 1 to 100 letters");
  }
  j = small_config();
  j["frames"] = "many";
  expect_config_error(j, "c.json: frames: expected an integer in [2, 100000], got \"many\"");
}

// The CSV rows without the timing columns, which are the only ones that differ between reruns.
std::vector<std::string> without_timings(const std::string& csv) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < csv.size()) {
    const size_t end = std::min(csv.find('\n', start), csv.size());
    std::string line = csv.substr(start, end - start);
    for (int k = 0; k < 5; ++k) line = line.substr(0, line.rfind(','));
    out.push_back(line);
    start = end + 1;
  }
  return out;
}

TEST(Sweep, TheTrackerAxisRunsOnKltTracksOfTheRenderedVideo) {
  nlohmann::ordered_json j = {{"name", "v"}, {"frames", 80}, {"seeds", {2}}};
  j["scenes"] = nlohmann::ordered_json::parse(R"([{"scene": "chain", "params": {"links": 3}}])");
  j["grids"] = nlohmann::ordered_json::parse(R"([{"tracker": ["synth", "klt"]}])");
  j["methods"] = nlohmann::ordered_json::parse(R"({"default": {}, "oracle": {"method": "oracle"}})");
  const SweepConfig c = parse_sweep_config(j, "v.json");
  const std::vector<eval::Run> runs = plan_runs(c);
  ASSERT_EQ(runs.size(), 2u);
  ASSERT_EQ(runs[1].noise.tracker, "klt");
  EXPECT_NE(csv_run_prefix(c, runs[1], "default").find(",klt"), std::string::npos);
  const std::vector<RunResult> synth = execute_run(c, runs[0]), klt = execute_run(c, runs[1]);
  for (const RunResult& r : klt) ASSERT_TRUE(r.error.empty()) << r.error;
  // KLT finds its own points, far more than the simulator samples, and they are scored.
  EXPECT_GT(klt[0].metrics.grouping.points, 3 * synth[0].metrics.grouping.points);
  EXPECT_EQ(klt[0].metrics.joints.matched, 2);
  EXPECT_LT(klt[0].metrics.joints.error_mean, 3.0);
  EXPECT_EQ(klt[1].metrics.joints.matched, 2);  // the oracle
}

TEST(Sweep, MethodsToldTheNumberOfParts) {
  auto j = small_config();
  j["methods"] = {{"ssc", {{"method", "ssc"}}}, {"oracle", {{"method", "oracle"}}}};
  const SweepConfig c = parse_sweep_config(j, "c.json");
  ASSERT_EQ(c.methods[0].kind, MethodKind::kSsc);
  const std::vector<eval::Run> runs = plan_runs(c);
  for (const eval::Run& run : {runs.front(), runs.back()}) {  // the 2-link chain, the finger
    const std::vector<RunResult> r = execute_run(c, run);
    ASSERT_TRUE(r[0].error.empty()) << r[0].error;
    EXPECT_EQ(r[0].metrics.grouping.parts_found, r[0].metrics.grouping.parts_true);  // told how many
    EXPECT_GT(r[0].metrics.joints.error_vs_oracle, 0);
  }
  // Any extracting method or ransac, told or not: told, the extraction finds the truth's number
  // of parts and ransac draws that many groups at most.
  j["methods"] = {{"told", {{"told", true}}},
                  {"ransac", {{"method", "ransac"}, {"told", false}}},
                  {"ransac-told", {{"method", "ransac"}}}};
  const SweepConfig t = parse_sweep_config(j, "c.json");
  EXPECT_TRUE(t.methods[0].told);
  EXPECT_FALSE(t.methods[1].told);
  EXPECT_TRUE(t.methods[2].told);
  for (const eval::Run& run : plan_runs(t)) {
    const std::vector<RunResult> r = execute_run(t, run);
    for (const RunResult& one : r) ASSERT_TRUE(one.error.empty()) << one.error;
    EXPECT_EQ(r[0].metrics.grouping.parts_found, r[0].metrics.grouping.parts_true);
    EXPECT_LE(r[2].metrics.grouping.parts_found, r[2].metrics.grouping.parts_true);  // it draws that many at most
  }
  j["methods"] = {{"x", {{"method", "ssc"}, {"told", false}}}};
  expect_config_error(j, "methods.x.told: ssc is always told the number of parts");
  j["methods"] = {{"x", {{"paper", true}, {"told", true}}}};
  expect_config_error(j, "methods.x.told: told the number of parts, the method needs motion_groups");
  j["methods"] = {{"b", {{"method", "baseline-threshold"}, {"threshold", 0.6}}}};
  const SweepConfig b = parse_sweep_config(j, "c.json");
  EXPECT_EQ(b.methods[0].options.pyramid.criterion, MergeCriterion::kThreshold);
  EXPECT_EQ(b.methods[0].options.pyramid.threshold, 0.6);
  EXPECT_FALSE(b.methods[0].options.motion.enabled);  // the paper's settings otherwise
  // The triangle baseline: the paper's parts, its own joints, which the scorer matches like any.
  j["methods"] = {{"t", {{"method", "baseline-triangles"}}}, {"paper", {{"paper", true}}}};
  const SweepConfig tb = parse_sweep_config(j, "c.json");
  EXPECT_EQ(tb.methods[0].kind, MethodKind::kBaselineTriangles);
  EXPECT_FALSE(tb.methods[0].options.motion.enabled);
  const std::vector<RunResult> tr = execute_run(tb, plan_runs(tb).front());
  ASSERT_TRUE(tr[0].error.empty()) << tr[0].error;
  EXPECT_EQ(tr[0].metrics.grouping.misclassification, tr[1].metrics.grouping.misclassification);  // same parts
  EXPECT_GT(tr[0].metrics.joints.found_joints, 0);
  j["methods"] = {{"x", {{"method", "baseline-triangles"}, {"told", true}}}};
  expect_config_error(j, "methods.x.told: the paper's baselines cannot be told the number of parts");
  // A grid's size is checked before its points are made (300³ points once took 3.7 GB first).
  {
    auto big = small_config();
    std::vector<double> many(300);
    for (int k = 0; k < 300; ++k) many[k] = 0.01 * (k + 1);
    big["grids"] = {{{"sigma", many}, {"elastic", many}, {"outliers", std::vector<int>{0}}, {"eps_r", many}}};
    expect_config_error(big, "grids[0]: 27000000 points x ");
  }
  j["methods"] = {{"x", {{"method", "kmeans"}}}};
  expect_config_error(j, "methods.x.method: expected \"extract\", \"oracle\", \"ssc\", \"ransac\", \"command\", \"baseline-threshold\" or \"baseline-triangles\", got \"kmeans\"");
}

TEST(Sweep, AUsersProgramIsAMethodAndItsFailuresAreFailedRuns) {
  const std::string dir = std::string(ARMATURE_SOURCE_DIR) + "/tests/data/methods/";
  auto j = small_config();
  auto command = [&](const std::string& script) {
    return nlohmann::ordered_json{{"method", "command"}, {"command", {"python3", dir + script, "{tracks}", "{model}"}}};
  };
  j["methods"] = {{"mine", command("one_part.py")}, {"fails", command("fails.py")}, {"bad", command("bad_model.py")},
                  {"missing", {{"method", "command"}, {"command", {"/nonexistent/program", "{tracks}", "{model}"}}}}};
  const SweepConfig c = parse_sweep_config(j, "c.json");
  ASSERT_EQ(c.methods[0].kind, MethodKind::kCommand);
  const std::vector<RunResult> r = execute_run(c, plan_runs(c).front());
  ASSERT_TRUE(r[0].error.empty()) << r[0].error;
  EXPECT_EQ(r[0].metrics.grouping.parts_found, 1);
  EXPECT_GT(r[0].metrics.grouping.misclassification, 0.3);  // two links as one part
  EXPECT_NE(r[1].error.find("command python3 exited with status 3: no luck with "), std::string::npos) << r[1].error;
  EXPECT_NE(r[2].error.find("command python3 wrote a bad model: {model}"), std::string::npos) << r[2].error;
  EXPECT_NE(r[2].error.find("parts"), std::string::npos) << r[2].error;
  EXPECT_NE(r[3].error.find("cannot start /nonexistent/program"), std::string::npos) << r[3].error;
  // Nothing is left behind in the temporary directory.
  for (const auto& entry : fs::directory_iterator(fs::temp_directory_path())) {
    EXPECT_EQ(entry.path().filename().string().find("armature-" + std::to_string(getpid()) + "-"), std::string::npos);
  }
  j["methods"] = {{"x", {{"method", "command"}, {"command", {"python3", "mine.py", "{tracks}"}}}}};
  expect_config_error(j, "methods.x.command: needs {model} in an argument");
  j["methods"] = {{"x", {{"method", "command"}, {"command", "python3 mine.py"}}}};
  expect_config_error(j, "methods.x.command: expected an array of strings");
  j["methods"] = {{"x", {{"method", "command"}, {"command", {"a", "{tracks}", "{model}"}}, {"eps_r", 3}}}};
  expect_config_error(j, "methods.x: a command method takes the key \"command\" and no other");
}

TEST(Sweep, ResultsDoNotDependOnTheNumberOfThreads) {
  const SweepConfig c = parse_sweep_config(small_config(), "c.json");
  const std::vector<eval::Run> runs = plan_runs(c);
  auto rows_with = [&](int jobs) {
    std::map<std::string, std::string> rows;
    execute_runs(c, runs, jobs, [&](const std::vector<RunResult>& results) {
      for (const RunResult& r : results) {
        const auto cols = without_timings(csv_row(c, r));
        rows[row_key(r.run.index, r.method)] = cols.at(0);
      }
    });
    return rows;
  };
  const auto one = rows_with(1), two = rows_with(2);
  EXPECT_EQ(one.size(), runs.size() * 2);
  EXPECT_EQ(one, two);
}

using armature::testing::CliRun;
CliRun run(const std::string& args) { return armature::testing::run_cli(args); }

class SweepCli : public armature::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    file("c.json", small_config().dump());
  }
};

TEST_F(SweepCli, WritesCsvSummaryAndPlotsAndResumes) {
  const CliRun first = run("sweep " + path("c.json") + " -o " + path("out"));
  ASSERT_EQ(first.status, 0) << first.output;
  const std::string csv = read_text_file(path("out/t.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 12 * 2);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), csv_header());
  EXPECT_TRUE(fs::exists(path("out/t.md")));
  EXPECT_TRUE(fs::exists(path("out/t-sigma.png")));
  EXPECT_TRUE(fs::exists(path("out/t-elastic.png")));
  EXPECT_TRUE(fs::exists(path("out/t-sigma.svg")));
  EXPECT_TRUE(fs::exists(path("out/t-elastic.svg")));
  // Interrupted after 4 runs (8 rows) and half of the fifth: resume redoes the fifth.
  size_t pos = 0;
  for (int line = 0; line < 9; ++line) pos = csv.find('\n', pos) + 1;
  const size_t half = csv.find('\n', pos) + 1;
  write_text_file_atomic(path("out/t.csv"), csv.substr(0, half));
  const CliRun resumed = run("sweep " + path("c.json") + " -o " + path("out") + " --no-report");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming: 4 done"), std::string::npos) << resumed.output;
  const std::string again = read_text_file(path("out/t.csv"));
  EXPECT_EQ(without_timings(again), without_timings(csv));
  EXPECT_EQ(again.substr(0, pos), csv.substr(0, pos)) << "rows already done are kept as they were";
}

// The user's method beside the config's, from the command line: --only keeps some of the
// config's, --method adds one (a command here); the config's rows are those of a run without it.
TEST_F(SweepCli, TheCommandLineChoosesAndAddsMethods) {
  const std::string mine = nlohmann::json{{"method", "command"},
                                          {"command", {"python3", std::string(ARMATURE_SOURCE_DIR) +
                                                                      "/tests/data/methods/one_part.py",
                                                                  "{tracks}", "{model}"}}}.dump();
  const CliRun plain = run("sweep " + path("c.json") + " -o " + path("plain") + " --only default --no-report");
  ASSERT_EQ(plain.status, 0) << plain.output;
  const CliRun added = armature::testing::run_cli({"sweep", path("c.json"), "-o", path("added"), "--only", "default",
                                                   "--method", "mine=" + mine, "--no-report"});
  ASSERT_EQ(added.status, 0) << added.output;
  const std::vector<std::string> alone = without_timings(read_text_file(path("plain/t.csv")));
  const std::vector<std::string> both = without_timings(read_text_file(path("added/t.csv")));
  ASSERT_EQ(alone.size(), 1u + 12);
  ASSERT_EQ(both.size(), 1u + 12 * 2);
  const std::string header = read_text_file(path("added/t.csv")).substr(0, csv_header().size());
  ASSERT_EQ(header, csv_header());
  std::vector<std::string> names;
  for (std::istringstream in(header); std::getline(in, names.emplace_back(), ',');) {}
  const size_t found = std::find(names.begin(), names.end(), "grouping.parts_found") - names.begin();
  ASSERT_LT(found, names.size());
  for (size_t k = 1; k < both.size(); ++k) {
    std::vector<std::string> cells;
    for (std::istringstream in(both[k]); std::getline(in, cells.emplace_back(), ',');) {}
    ASSERT_GT(cells.size(), found) << both[k];
    if (k % 2 == 1) {
      EXPECT_EQ(cells[1], "default");
      EXPECT_EQ(both[k], alone[(k + 1) / 2]) << "the config's rows as without the user's method";
    } else {
      EXPECT_EQ(cells[1], "mine");
      EXPECT_EQ(cells[found], "1") << both[k];  // every point in one part
    }
  }
  const CliRun unknown = run("sweep " + path("c.json") + " -o " + path("u") + " --only default,kmeans");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.output.find("has no method kmeans (it has paper, default)"), std::string::npos) << unknown.output;
  const CliRun twice = armature::testing::run_cli({"sweep", path("c.json"), "-o", path("u"), "--method", "paper={}"});
  EXPECT_EQ(twice.status, 1);
  EXPECT_NE(twice.output.find("--method paper: the sweep already has a method of that name"), std::string::npos)
      << twice.output;
  const CliRun comma = armature::testing::run_cli({"sweep", path("c.json"), "-o", path("u"), "--method", "a,b={}"});
  EXPECT_EQ(comma.status, 1);
  EXPECT_NE(comma.output.find("NAME non-empty and without commas"), std::string::npos) << comma.output;
  EXPECT_FALSE(fs::exists(path("u/t.csv")));
}

TEST_F(SweepCli, ShardsMergeToTheWholeSweep) {
  ASSERT_EQ(run("sweep " + path("c.json") + " -o " + path("whole") + " --no-report").status, 0);
  for (const char* k : {"1/3", "2/3", "3/3"}) {
    const CliRun r = run("sweep " + path("c.json") + " -o " + path("shards") + " --shard " + k);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const CliRun merged = run("sweep " + path("c.json") + " -o " + path("merged") + " --no-report --merge " +
                            path("shards/t.shard-1-of-3.csv") + " " + path("shards/t.shard-2-of-3.csv") + " " +
                            path("shards/t.shard-3-of-3.csv"));
  ASSERT_EQ(merged.status, 0) << merged.output;
  EXPECT_EQ(without_timings(read_text_file(path("merged/t.csv"))), without_timings(read_text_file(path("whole/t.csv"))));
  // A missing shard is an error.
  const CliRun partial = run("sweep " + path("c.json") + " -o " + path("partial") + " --no-report --merge " +
                             path("shards/t.shard-1-of-3.csv"));
  EXPECT_NE(partial.status, 0);
  EXPECT_NE(partial.output.find("rows are missing"), std::string::npos) << partial.output;
}

TEST_F(SweepCli, RefusesACsvOfAnotherConfig) {
  ASSERT_EQ(run("sweep " + path("c.json") + " -o " + path("out") + " --no-report").status, 0);
  auto other = small_config();
  other["seeds"] = {5, 6};
  write_text_file_atomic(path("c.json"), other.dump());
  const CliRun r = run("sweep " + path("c.json") + " -o " + path("out") + " --no-report");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("does not match this config"), std::string::npos) << r.output;
}

TEST_F(SweepCli, BadConfigsAndShardsAreRefused) {
  write_text_file_atomic(path("bad.json"), "{\"name\": \"x\", ");
  CliRun r = run("sweep " + path("bad.json") + " -o " + path("out"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("bad.json: not valid JSON"), std::string::npos) << r.output;
  r = run("sweep " + path("c.json") + " -o " + path("out") + " --shard 4/3");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--shard expects K/N"), std::string::npos) << r.output;
}

// --shard auto: a Slurm array task's shard, from 0-based and 1-based arrays alike.
TEST(SweepFiles, ShardAutoIsTheSlurmArrayTasks) {
  auto from = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      const auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  const Shard a = slurm_array_shard(from({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                                          {"SLURM_ARRAY_TASK_MIN", "0"}}));
  EXPECT_EQ(a.index, 1);
  EXPECT_EQ(a.count, 4);
  const Shard b = slurm_array_shard(from({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                                          {"SLURM_ARRAY_TASK_MIN", "1"}}));
  EXPECT_EQ(b.index, 4);
  EXPECT_EQ(b.count, 4);
  auto message = [&](std::map<std::string, std::string> vars) {
    try {
      slurm_array_shard(from(std::move(vars)));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}).find("SLURM_ARRAY_TASK_ID is not set (not a Slurm array job)"), std::string::npos);
  EXPECT_NE(message({{"SLURM_ARRAY_TASK_ID", "2"}}).find("SLURM_ARRAY_TASK_COUNT is not set"), std::string::npos);
  EXPECT_NE(message({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}).find("must be an integer"),
            std::string::npos);
  EXPECT_NE(message({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "1"}})
                .find("task 5 is not among the 4 tasks from 1"),
            std::string::npos);
}

TEST(SweepFiles, ShardsPartitionThePlan) {
  const SweepConfig c = parse_sweep_config(small_config(), "c.json");
  const std::vector<eval::Run> plan = plan_runs(c);
  std::vector<int> seen(plan.size(), 0);
  for (int k = 1; k <= 5; ++k) {
    for (const eval::Run& r : shard_runs(plan, parse_shard(std::to_string(k) + "/5"))) {
      EXPECT_EQ(r.index % 5, k - 1);
      ++seen[r.index];
    }
  }
  EXPECT_EQ(seen, std::vector<int>(plan.size(), 1));
  for (const char* bad : {"0/3", "4/3", "1/0", "1-3", "1/3x", ""}) EXPECT_THROW(parse_shard(bad), Error) << bad;
  EXPECT_EQ(sweep_csv_path("d", c, {}), "d/t.csv");
  EXPECT_EQ(sweep_csv_path("d", c, {2, 3}), "d/t.shard-2-of-3.csv");
  EXPECT_EQ(columns_path("d/t.csv"), "d/t.columns.json");
}

class SweepFilesRun : public armature::testing::TempDirTest {};

// A shard resumed from its CSV runs only what the CSV lacks, and ends as the CSV of a run that
// was never interrupted; the merge of every shard is the whole sweep.
TEST_F(SweepFilesRun, ResumesWhereItStoppedAndMergesShards) {
  auto j = small_config();
  j["seeds"] = {1};
  const SweepConfig c = parse_sweep_config(j, "c.json");
  const std::vector<eval::Run> plan = plan_runs(c);
  const auto quiet = [](const ShardOutcome&) {};
  size_t ran = 0;
  const auto count = [&ran](size_t, size_t) { ++ran; };
  const ShardOutcome whole = run_sweep_shard(c, path("whole"), {}, 2, quiet, count);
  EXPECT_EQ(ran, plan.size());
  const std::string full = read_text_file(whole.csv);
  // Cut the CSV after its first three rows, as an interrupted sweep leaves it.
  std::string cut = full.substr(0, full.find('\n') + 1);
  size_t at = cut.size();
  for (int row = 0; row < 3; ++row) at = full.find('\n', at) + 1;
  cut = full.substr(0, at);
  std::filesystem::create_directories(path("resumed"));
  // ... and the fourth cut in the middle (25 of its fields), as a kill during the write leaves it.
  const std::string fourth = full.substr(at, full.find('\n', at) - at);
  size_t mid = 0;
  for (int field = 0; field < 25; ++field) mid = fourth.find(',', mid) + 1;
  file("resumed/t.csv", cut + fourth.substr(0, mid - 1));
  std::filesystem::copy_file(columns_path(whole.csv), path("resumed/t.columns.json"));
  ran = 0;
  const ShardOutcome resumed = run_sweep_shard(c, path("resumed"), {}, 1, quiet, count);
  EXPECT_EQ(resumed.resumed, 1u);  // run 0 had both methods' rows; run 1 only one, whole
  EXPECT_EQ(ran, plan.size() - 1);
  EXPECT_EQ(without_timings(read_text_file(resumed.csv)), without_timings(full));
  EXPECT_TRUE(std::filesystem::exists(columns_path(resumed.csv)));
  std::vector<std::string> parts;
  for (int k = 1; k <= 2; ++k) parts.push_back(run_sweep_shard(c, path("shards"), {k, 2}, 1, quiet, count).csv);
  EXPECT_EQ(without_timings(read_text_file(merge_sweep_csvs(c, path("merged"), parts))), without_timings(full));
  try {
    merge_sweep_csvs(c, path("partial"), {parts[0]});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rows are missing"), std::string::npos) << e.what();
  }
  // Rows of another build are refused, whether resumed or merged: the file, the two builds, and
  // what to do; nothing is run and the CSV stays as it was.
  const std::string columns = read_text_file(columns_path(parts[1]));
  const std::string mine = "\"build\": \"" + build_id() + "\"";
  ASSERT_NE(columns.find(mine), std::string::npos) << columns;
  std::string theirs = columns;
  theirs.replace(columns.find(mine), mine.size(), "\"build\": \"0123456789abcdef\"");
  file("shards/t.shard-2-of-2.columns.json", theirs);
  const std::string before = read_text_file(parts[1]);
  for (const bool merging : {false, true}) {
    try {
      if (merging) {
        merge_sweep_csvs(c, path("mixed"), parts);
      } else {
        run_sweep_shard(c, path("shards"), {2, 2}, 1, quiet, count);
      }
      FAIL() << merging;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(columns_path(parts[1]) + ": written by build 0123456789abcdef, not by build "),
                std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("move " + parts[1] + " away"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(read_text_file(parts[1]), before);
  EXPECT_FALSE(std::filesystem::exists(path("mixed/t.csv")));
  std::filesystem::remove(columns_path(parts[1]));
  try {
    run_sweep_shard(c, path("shards"), {2, 2}, 1, quiet, count);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(columns_path(parts[1]) + ": records no build"), std::string::npos) << e.what();
  }
  // A row of another config is refused, naming the file and line.
  auto other = j;
  other["frames"] = 61;
  try {
    const SweepConfig o = parse_sweep_config(other, "o.json");
    read_csv_rows(whole.csv, o, plan_runs(o));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(whole.csv + ":2: run 0 does not match this config"), std::string::npos)
        << e.what();
  }
  // A cut row that is not the last is no interruption: an error naming the line.
  const size_t second = full.find('\n', full.find('\n') + 1) + 1;
  const std::string first_row = full.substr(full.find('\n') + 1, second - full.find('\n') - 1);
  file("bad.csv", full.substr(0, second) + first_row.substr(0, 40) + "\n" + full.substr(second));
  try {
    read_csv_rows(path("bad.csv"), c, plan);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: a row of "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armature::eval
