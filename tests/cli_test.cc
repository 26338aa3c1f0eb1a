// The `armature` command: exit codes, messages, and no output on bad input.
#include "armature/eval/process.h"
#include "armature/eval/sweep.h"
#include "armature/extract.h"
#include "armature/json.h"
#include "armature/model_json.h"
#include "armature/trajectories_io.h"

#include "cli_run.h"
#include "armature/synth/analytic.h"

#include "temp_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace armature {
namespace {

namespace fs = std::filesystem;

using testing::CliRun;
CliRun run(const std::string& args) { return testing::run_cli(args); }

class Cli : public testing::TempDirTest {
 protected:
  std::string chain_csv() const {
    return file("chain.csv", trajectories_to_csv(synth::make_chain(synth::chain_options(3, 100, 0.3)).tracks));
  }

  // Exits non-zero, says `needle`, and leaves no model behind.
  void expect_failure(const std::string& args, const std::string& needle) const {
    const CliRun r = run(args + " -o " + path("model.json"));
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("model.json")));
    for (const auto& e : fs::directory_iterator(dir_)) {
      EXPECT_EQ(e.path().filename().string().find(".model.json.partial"), std::string::npos) << "a temporary left";
    }
  }
};

TEST_F(Cli, ExtractWritesTheModelAndSummarises) {
  const CliRun r = run("extract " + chain_csv() + " -o " + path("model.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 part(s), 2 joint(s)"), std::string::npos) << r.output;
  const auto model = nlohmann::json::parse(read_text_file(path("model.json")));
  EXPECT_EQ(model["parts"].size(), 3u);
  EXPECT_EQ(model["joints"].size(), 2u);
  EXPECT_EQ(model["tree"].size(), 2u);
}

TEST_F(Cli, MethodsToldTheNumberOfGroups) {
  const std::string csv = chain_csv();
  ASSERT_EQ(run("extract " + csv + " --method ssc --groups 3 -o " + path("model.json")).status, 0);
  const auto model = nlohmann::json::parse(read_text_file(path("model.json")));
  EXPECT_EQ(model["parts"].size(), 3u);
  EXPECT_EQ(model["joints"].size(), 2u);
  fs::remove(path("model.json"));
  expect_failure("extract " + csv + " --method ssc", "--method ssc needs --groups K");
  expect_failure("extract " + csv + " --method baseline-threshold --groups 3", "cannot be told the number of parts");
  expect_failure("extract " + csv + " --paper --groups 3", "needs motion_groups");
  // The default told two parts for the three links: two links become one part, every point
  // labelled (that part is not rigid, so its joint need not pass verification).
  ASSERT_EQ(run("extract " + csv + " --groups 2 -o " + path("model.json")).status, 0);
  const auto told = nlohmann::json::parse(read_text_file(path("model.json")));
  EXPECT_EQ(told["parts"].size(), 2u);
  EXPECT_EQ(told["unassigned"].size(), 0u);
  EXPECT_EQ(told["motion"]["groups"], 2);
  fs::remove(path("model.json"));
  expect_failure("extract " + csv + " --method ssc --groups 1000", "groups must be in [1, ");
}

// `extract --method` runs each method as sweeps and the Hopkins table do (eval::method_of_kind,
// eval::method_model): the model JSON it writes is the library's, byte for byte.
TEST_F(Cli, ExtractRunsTheMethodsAsSweepsDo) {
  const std::string csv = chain_csv();
  const Trajectories tracks = read_trajectories(csv);
  struct Case {
    std::string flags, kind;
    int groups;
  };
  for (const Case& c : std::vector<Case>{{"", "extract", 0},
                                         {"--groups 3", "extract", 3},
                                         {"--method ssc --groups 3", "ssc", 3},
                                         {"--method ransac", "ransac", 0},
                                         {"--method ransac --groups 2", "ransac", 2},
                                         {"--paper --method baseline-threshold", "baseline-threshold", 0},
                                         {"--paper --method baseline-triangles", "baseline-triangles", 0}}) {
    SCOPED_TRACE(c.flags);
    ASSERT_EQ(run("extract " + csv + " " + c.flags + " --no-timings -o " + path("cli.json")).status, 0);
    const eval::MethodSpec m = eval::method_of_kind(c.kind, "test");
    write_model_json(eval::method_model(m, tracks, c.groups, 1, m.options), path("library.json"), false);
    EXPECT_EQ(read_text_file(path("cli.json")), read_text_file(path("library.json")));
  }
}

TEST_F(Cli, RerunWithoutTimingsIsByteIdentical) {
  const std::string csv = chain_csv();
  ASSERT_EQ(run("extract " + csv + " --no-timings -o " + path("a.json")).status, 0);
  ASSERT_EQ(run("extract " + csv + " --no-timings -o " + path("b.json")).status, 0);
  EXPECT_EQ(read_text_file(path("a.json")), read_text_file(path("b.json")));
  EXPECT_EQ(read_text_file(path("a.json")).find("timings"), std::string::npos);
}

TEST_F(Cli, OneAndTwoThreadsWriteTheSameModel) {
  ASSERT_EQ(run("synth --scene human --frames 150 --sigma 1 --elastic 2 --seed 3 -o " + path("h")).status, 0);
  ASSERT_EQ(run("extract " + path("h/tracks.csv") + " --threads 1 --no-timings -o " + path("1.json")).status, 0);
  ASSERT_EQ(run("extract " + path("h/tracks.csv") + " --threads 2 --no-timings -o " + path("2.json")).status, 0);
  const std::string one = read_text_file(path("1.json"));
  EXPECT_EQ(one, read_text_file(path("2.json")));
  EXPECT_GT(nlohmann::json::parse(one)["joints"].size(), 3u);
}

TEST_F(Cli, OptionsReachTheModel) {
  ASSERT_EQ(run("extract " + chain_csv() + " --eps-r 12.5 --eps-a 0.3 --eps-v 8 --windows 10 "
                "--alpha 2 --criterion part-signal -o " + path("model.json")).status, 0);
  const auto o = nlohmann::json::parse(read_text_file(path("model.json")))["options"];
  EXPECT_EQ(o["eps_r"], 12.5);
  EXPECT_EQ(o["eps_a"], 0.3);
  EXPECT_EQ(o["eps_v"], 8.0);
  EXPECT_EQ(o["windows"], 10);
  EXPECT_EQ(o["alpha"], 2.0);
  EXPECT_EQ(o["criterion"], "part-signal");
}

TEST_F(Cli, AModelWithoutPartsSaysWhy) {
  const CliRun r = run("extract " + chain_csv() + " --eps-r 0.001 --no-adaptive-eps-r -o " + path("model.json"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 part(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("note: no part found"), std::string::npos) << r.output;
  EXPECT_TRUE(nlohmann::json::parse(read_text_file(path("model.json")))["parts"].empty());
}

TEST_F(Cli, HelpExplainsOptionsWithUnits) {
  const CliRun r = run("extract --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"--eps-r", "px", "--eps-a", "rad", "--eps-v", "--windows", "--alpha",
                        "--criterion", "--paper", "--no-timings"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
  }
}

TEST_F(Cli, SettingsBesidePaperChangeThePapersMethod) {
  // Whatever the order on the command line, --paper is the start and --eps-r changes it.
  ASSERT_EQ(run("extract " + chain_csv() + " --eps-r 10 --paper -o " + path("model.json")).status, 0);
  const auto o = nlohmann::json::parse(read_text_file(path("model.json")))["options"];
  ExtractOptions expected = ExtractOptions::paper();
  expected.filter.max_length_variation = 10;
  EXPECT_EQ(o, nlohmann::json(settings_to_json(extract_settings(), expected)));
}

TEST_F(Cli, OutOfRangeOptionsAreRefused) {
  const std::string csv = chain_csv();
  expect_failure("extract " + csv + " --eps-a 4", "eps_a: must be in (0, pi), got 4");
  expect_failure("extract " + csv + " --eps-r -2", "eps_r: must be in (0, inf)");
  expect_failure("extract " + csv + " --windows 0", "windows: must be in [1, 10000]");
  expect_failure("extract " + csv + " --windows 4.5", "windows: expected an integer, got '4.5'");
  expect_failure("extract " + csv + " --criterion median", "criterion: expected one of mst, part-signal");
  expect_failure("extract " + csv + " --eps-v abc", "--eps-v");
}

TEST_F(Cli, BadInputFilesAreRefused) {
  const std::string h = "frame,point,x,y\n";
  expect_failure("extract " + path("none.csv"), "none.csv: cannot open");
  expect_failure("extract " + file("cols.csv", "frame,point,x\n0,0,1\n"), "cols.csv:1: expected the header");
  expect_failure("extract " + file("few.csv", h + "0,0,0,0\n0,1,1,0\n1,0,0,0\n1,1,1,0\n"), "at least 3 points");
  expect_failure("extract " + file("one.csv", h + "0,0,0,0\n0,1,1,0\n0,2,0,1\n"), "at least 2 frames");
  expect_failure("extract " + file("line.csv", h + "0,0,0,0\n0,1,1,1\n0,2,2,2\n1,0,0,0\n1,1,1,1\n1,2,2,2\n"), "collinear");
  expect_failure("extract " + file("dup.csv", h + "0,0,0,0\n0,1,0,0\n0,2,0,1\n1,0,0,0\n1,1,1,0\n1,2,0,1\n"),
                 "points 0 and 1 are both at (0, 0) in frame 0");
  expect_failure("extract " + file("nan.csv", h + "0,0,0,0\n0,1,1,0\n0,2,nan,1\n"), "nan.csv:4: x must be finite");
  expect_failure("extract " + file("text.csv", h + "0,0,0,0\n0,1,one,0\n"), "text.csv:3: x must be a number");
  expect_failure("extract " + file("neg.csv", h + "0,-4,0,0\n"), "neg.csv:2: point id must be ≥ 0");
  expect_failure("extract " + file("gap.csv", h + "0,0,0,0\n0,1,1,0\n0,2,0,1\n1,0,0,0\n1,1,1,0\n"),
                 "no 3 tracks are seen together in 2 consecutive frames of 0..1; the method needs at least 3");
  expect_failure("extract --paper " + path("gap.csv"),
                 "2 of 3 tracks are seen in every frame 0..1; the method uses only those, and needs at least 3");
}

TEST_F(Cli, VersionUsageErrorsAndBadInputExitWithTheirOwnStatus) {
  const CliRun version = run("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.output, "armature " ARMATURE_VERSION "\n");
  EXPECT_EQ(run("extract --help").status, 0);
  // Usage errors: 2, whichever rule of the command line failed.
  EXPECT_EQ(run("extract " + chain_csv() + " --no-such-flag -o " + path("m.json")).status, 2);
  EXPECT_EQ(run("extract " + chain_csv() + " --eps-r -1 -o " + path("m.json")).status, 2);
  EXPECT_EQ(run("extract " + chain_csv()).status, 2);  // no -o
  EXPECT_EQ(run("").status, 2);                         // no command
  // Bad input: 1.
  EXPECT_EQ(run("extract " + file("bad.csv", "frame,point,x,y\n0,0,zero,0\n") + " -o " + path("m.json")).status, 1);
  EXPECT_EQ(run("extract " + path("missing.csv") + " -o " + path("m.json")).status, 1);
  EXPECT_FALSE(fs::exists(path("m.json")));
}

TEST_F(Cli, DashReadsStandardInputAndWritesStandardOutput) {
  const std::string csv = chain_csv();
  ASSERT_EQ(run("extract " + csv + " --no-timings -o " + path("file.json")).status, 0);
  // Tracks from standard input, the model to standard output and the summary to standard error.
  ASSERT_EQ(testing::run_cli_with_streams("extract - --no-timings -o -", csv, path("out.json"), path("err.txt")), 0)
      << read_text_file(path("err.txt"));
  const std::string err = read_text_file(path("err.txt"));
  EXPECT_NE(err.find("-: 84 points, 100 frames"), std::string::npos) << err;
  // Byte for byte the model written to a file.
  EXPECT_EQ(read_text_file(path("out.json")), read_text_file(path("file.json")));
  // A model read from standard input scores like one read from a file.
  ASSERT_EQ(run("synth --scene chain --frames 60 --seed 2 -o " + path("s")).status, 0);
  ASSERT_EQ(run("extract " + path("s/tracks.csv") + " -o " + path("s/model.json")).status, 0);
  const CliRun from_file = run("score " + path("s/truth.json") + " " + path("s/model.json"));
  ASSERT_EQ(from_file.status, 0) << from_file.output;
  ASSERT_EQ(testing::run_cli_with_streams("score " + path("s/truth.json") + " -", path("s/model.json"),
                                          path("score.txt"), path("score_err.txt")),
            0)
      << read_text_file(path("score_err.txt"));
  EXPECT_EQ(read_text_file(path("score.txt")), from_file.output);
  // A picture to standard output: PNG unless --format says otherwise, the bytes a file gets.
  const std::string draw = "overlay " + path("s/tracks.csv") + " --model " + path("s/model.json") + " --frames 0,59";
  ASSERT_EQ(run(draw + " -o " + path("o.png")).status, 0);
  ASSERT_EQ(run(draw + " -o " + path("o.picture") + " --format JPG").status, 0);
  ASSERT_EQ(testing::run_cli_with_streams(draw + " -o -", "/dev/null", path("png.out"), path("png.err")), 0);
  ASSERT_EQ(testing::run_cli_with_streams(draw + " -o - --format jpg", "/dev/null", path("jpg.out"), path("jpg.err")), 0);
  EXPECT_EQ(read_text_file(path("png.out")), read_text_file(path("o.png")));
  EXPECT_EQ(read_text_file(path("jpg.out")), read_text_file(path("o.picture")));
  EXPECT_EQ(read_text_file(path("jpg.out")).substr(0, 2), "\xff\xd8");  // JPEG
  EXPECT_NE(read_text_file(path("png.err")).find("wrote -"), std::string::npos) << read_text_file(path("png.err"));
  EXPECT_EQ(run(draw + " -o - --format gif").status, 2);  // not a type it writes: a usage error
  const CliRun video = run(draw + " --video -");
  EXPECT_EQ(video.status, 1);
  EXPECT_NE(video.output.find("--video: a video cannot be written to standard output"), std::string::npos)
      << video.output;
  // Bad input on standard input is named "-".
  ASSERT_EQ(testing::run_cli_with_streams("extract - -o -", file("bad.csv", "frame,point,x,y\n0,0,zero,0\n"),
                                          path("bad_out.json"), path("bad_err.txt")),
            1);
  EXPECT_NE(read_text_file(path("bad_err.txt")).find("-:2: x must be a number"), std::string::npos)
      << read_text_file(path("bad_err.txt"));
  EXPECT_EQ(read_text_file(path("bad_out.json")), "");
}

// A user's own labelled tracks: points[{id, part}] is truth enough for the grouping metrics,
// which come out as with the simulator's whole truth; the joints, of which it says nothing,
// are not scored.
TEST_F(Cli, ScoresTheUsersOwnPointLabels) {
  ASSERT_EQ(run("synth --scene human --frames 120 --sigma 0.5 --elastic 1 --seed 5 --outliers 0.05 -o " + path("s")).status, 0);
  ASSERT_EQ(run("extract " + path("s/tracks.csv") + " -o " + path("model.json")).status, 0);
  const auto truth = nlohmann::json::parse(read_text_file(path("s/truth.json")));
  nlohmann::json mine = {{"points", nlohmann::json::array()}};
  for (const auto& p : truth["points"]) {
    if (p["kind"] == "outlier") {
      mine["points"].push_back({{"id", p["id"]}, {"part", -1}});  // kind: "outlier", as the simulator says
    } else {
      mine["points"].push_back({{"id", p["id"]}, {"part", p["part"]}});
    }
  }
  const std::string labels = file("labels.json", mine.dump());
  const CliRun full = run("score " + path("s/truth.json") + " " + path("model.json"));
  const CliRun own = run("score " + labels + " " + path("model.json"));
  ASSERT_EQ(full.status, 0) << full.output;
  ASSERT_EQ(own.status, 0) << own.output;
  const auto a = nlohmann::json::parse(full.output), b = nlohmann::json::parse(own.output);
  EXPECT_EQ(a["grouping"], b["grouping"]);
  EXPECT_GT(a["joints"]["true"].get<int>(), 0);
  EXPECT_EQ(b["joints"]["true"], 0);
  EXPECT_TRUE(b["joints"]["precision"].is_null()) << b.dump();
  EXPECT_TRUE(b["tree"]["precision"].is_null()) << b.dump();
  const CliRun text = run("score " + labels + " " + path("model.json") + " --text");
  EXPECT_NE(text.output.find("joint precision –"), std::string::npos) << text.output;
  EXPECT_EQ(text.output.find("nan"), std::string::npos) << text.output;
  // What it does give is checked as the simulator's truth is.
  const CliRun bad = run("score " + file("bad.json", R"({"points": [{"id": 0, "part": -2}]})") + " " + path("model.json"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("bad.json: points[0].part: expected a part id ≥ 0, or −1 for none"), std::string::npos)
      << bad.output;
  const CliRun no_frames = run("score " + file("j.json", R"({"points": [], "joints": [{"parts": [0, 1], "track": []}]})") +
                               " " + path("model.json"));
  EXPECT_NE(no_frames.output.find("j.json.frames: needed to score the joints' tracks"), std::string::npos)
      << no_frames.output;
}

// A Hopkins sequence to the CSV and the truth every command reads: the same model from either,
// the same score against the labels as against the .mat.
TEST_F(Cli, ConvertsAHopkinsSequenceToTracksAndLabels) {
  const std::string mat = ARMATURE_SOURCE_DIR "/tests/data/hopkins155/arm/arm_truth.mat";
  const CliRun convert = run("convert " + mat + " " + path("arm.csv") + " --labels " + path("arm.json"));
  ASSERT_EQ(convert.status, 0) << convert.output;
  EXPECT_NE(convert.output.find("77 points, 30 frames"), std::string::npos) << convert.output;
  ASSERT_EQ(run("extract " + mat + " --no-timings -o " + path("from_mat.json")).status, 0);
  ASSERT_EQ(run("extract " + path("arm.csv") + " --no-timings -o " + path("from_csv.json")).status, 0);
  EXPECT_EQ(read_text_file(path("from_csv.json")), read_text_file(path("from_mat.json")));
  const CliRun by_mat = run("score " + mat + " " + path("from_csv.json"));
  const CliRun by_labels = run("score " + path("arm.json") + " " + path("from_csv.json"));
  ASSERT_EQ(by_labels.status, 0) << by_labels.output;
  EXPECT_EQ(by_labels.output, by_mat.output);
  // Only CSV is written, and only a .mat has labels; either mistake writes nothing.
  const CliRun to_mat = run("convert " + path("arm.csv") + " " + path("out.mat"));
  EXPECT_EQ(to_mat.status, 1);
  EXPECT_NE(to_mat.output.find("out.mat: trajectories are written as CSV"), std::string::npos) << to_mat.output;
  const CliRun no_labels = run("convert " + path("arm.csv") + " " + path("out.csv") + " --labels " + path("l.json"));
  EXPECT_EQ(no_labels.status, 1);
  EXPECT_FALSE(fs::exists(path("out.mat")) || fs::exists(path("out.csv")) || fs::exists(path("l.json")));
}

// The Hopkins table's columns are the methods as `extract --method` runs them: the paper's
// baselines' parts and misclassification are those of their models, scored against the labels.
TEST_F(Cli, TheHopkinsTableRunsEveryMethodOnEachSequence) {
  const std::string mat = ARMATURE_SOURCE_DIR "/tests/data/hopkins155/arm/arm_truth.mat";
  fs::create_directories(path("seqs/arm"));
  fs::copy_file(mat, path("seqs/arm/arm_truth.mat"));
  const CliRun table = run("hopkins " + path("seqs") + " -j 1 -o " + path("h.md"));
  ASSERT_EQ(table.status, 0) << table.output;
  const std::string md = read_text_file(path("h.md"));
  auto cells_of = [&](const std::string& start, size_t from = 0) {
    const size_t at = md.find(start, from);
    std::vector<std::string> cells;
    EXPECT_NE(at, std::string::npos) << start;
    if (at == std::string::npos) return cells;
    std::istringstream line(md.substr(at, md.find('\n', at) - at));
    for (std::string cell; std::getline(line, cell, '|');) {
      cell.erase(0, cell.find_first_not_of(' '));
      cell.erase(cell.find_last_not_of(' ') + 1);
      cells.push_back(cell);
    }
    return cells;
  };
  const std::vector<std::string> heading = cells_of("| sequence |"), row = cells_of("| arm |");
  ASSERT_EQ(heading.size(), row.size());
  // Each column against the model `extract` writes with its flags, scored.
  const std::pair<std::string, std::string> columns[] = {
      {"baseline-threshold", "--paper --method baseline-threshold"},
      {"baseline-triangles", "--paper --method baseline-triangles"},
      {"affine told", "--motion-model affine --groups 2"}};
  for (const auto& [method, flags] : columns) {
    const auto column = std::find(heading.begin(), heading.end(), method + ": parts");
    ASSERT_NE(column, heading.end()) << method;
    const size_t k = column - heading.begin();
    std::string file = method;
    std::replace(file.begin(), file.end(), ' ', '-');  // run() splits at spaces
    const std::string json = path(file + ".json");
    ASSERT_EQ(run("extract " + mat + " " + flags + " -o " + json).status, 0) << method;
    const CliRun scored = run("score " + mat + " " + json);
    ASSERT_EQ(scored.status, 0) << scored.output;
    const auto model = nlohmann::json::parse(read_text_file(json));
    const auto score = nlohmann::json::parse(scored.output);
    EXPECT_EQ(row[k], std::to_string(model["parts"].size())) << method;
    char percent[16];
    std::snprintf(percent, sizeof percent, "%.1f", 100 * score["grouping"]["misclassification"].get<double>());
    EXPECT_EQ(row[k + 1], percent) << method;
  }
  EXPECT_EQ(row[std::find(heading.begin(), heading.end(), "affine told: parts") - heading.begin()], "2");
  for (const std::string method :
       {"paper", "default", "default told", "affine told", "ssc told", "ransac", "ransac told"}) {
    EXPECT_NE(std::find(heading.begin(), heading.end(), method + ": parts"), heading.end()) << method;
  }
  // Where each method's misclassified points are: the shares (unassigned / split / mixed) add
  // up to its mean misclassification, the sequence's own here. The paper leaves the arm in 11
  // parts, so most of its error is split off.
  const size_t shares = md.find("## Where the misclassified points are");
  ASSERT_NE(shares, std::string::npos);
  for (const std::string method : {"paper", "default", "ssc told", "ransac"}) {
    const std::vector<std::string> mean = cells_of("| " + method + " |"), split = cells_of("| " + method + " |", shares);
    ASSERT_GE(split.size(), 3u) << method;
    double unassigned = 0, off = 0, mixed = 0;
    ASSERT_EQ(std::sscanf(split[2].c_str(), "%lf / %lf / %lf", &unassigned, &off, &mixed), 3) << split[2];
    EXPECT_NEAR(unassigned + off + mixed, std::stod(mean[2]), 0.15) << method;
    if (method == "paper") {
      EXPECT_GT(off, mixed + unassigned) << split[2];
    }
  }
}

// A column of the user's beside the table's own: a command method (argument vector, no shell)
// scored like the others, here as its own model scores directly; --only picks the table's own.
// A command that fails on a sequence stops the table with its message, and nothing is written.
TEST_F(Cli, TheHopkinsTableRunsTheUsersMethodBesideTheChosenColumns) {
  const std::string mat = ARMATURE_SOURCE_DIR "/tests/data/hopkins155/arm/arm_truth.mat";
  const std::string scripts = ARMATURE_SOURCE_DIR "/tests/data/methods/";
  fs::create_directories(path("seqs/arm"));
  fs::copy_file(mat, path("seqs/arm/arm_truth.mat"));
  auto command = [&](const std::string& script) {
    return nlohmann::json{{"method", "command"}, {"command", {"python3", scripts + script, "{tracks}", "{model}"}}}.dump();
  };
  const CliRun table = testing::run_cli(
      {"hopkins", path("seqs"), "-j", "1", "--only", "default-told", "--method", "mine=" + command("one_part.py"),
       "-o", path("h.md")});
  ASSERT_EQ(table.status, 0) << table.output;
  const std::string md = read_text_file(path("h.md"));
  EXPECT_NE(md.find("| default told: parts | % by parts | % by trees | mine: parts | % by parts | % by trees |"),
            std::string::npos) << md;
  EXPECT_EQ(md.find("paper: parts"), std::string::npos);
  EXPECT_EQ(md.find("| ssc told |"), std::string::npos);
  // The script's model of the same tracks, scored against the labels.
  ASSERT_EQ(run("convert " + mat + " " + path("arm.csv")).status, 0);
  const eval::ProgramRun own = eval::run_program({"python3", scripts + "one_part.py", path("arm.csv"), path("own.json")});
  ASSERT_EQ(own.status, 0) << own.output << own.error;
  const CliRun scored = run("score " + mat + " " + path("own.json"));
  ASSERT_EQ(scored.status, 0) << scored.output;
  char row[64];
  std::snprintf(row, sizeof row, "| 1 | %.1f | %.1f |",
                100 * nlohmann::json::parse(scored.output)["grouping"]["misclassification"].get<double>(),
                100 * nlohmann::json::parse(scored.output)["grouping"]["misclassification"].get<double>());
  const size_t arm = md.find("| arm |");
  ASSERT_NE(arm, std::string::npos);
  const std::string line = md.substr(arm, md.find('\n', arm) - arm);
  EXPECT_EQ(line.substr(line.size() - std::strlen(row)), row) << line;

  const CliRun failed = testing::run_cli(
      {"hopkins", path("seqs"), "-j", "1", "--only", "default", "--method", "bad=" + command("fails.py"), "-o", path("f.md")});
  EXPECT_EQ(failed.status, 1);
  EXPECT_NE(failed.output.find("arm, method bad: command python3 exited with status 3: no luck with "), std::string::npos)
      << failed.output;
  EXPECT_FALSE(fs::exists(path("f.md")));
  const CliRun unknown = run("hopkins " + path("seqs") + " --only default,kmeans -o " + path("u.md"));
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.output.find("--only: no column kmeans (expected some of paper, default, default-told,"),
            std::string::npos) << unknown.output;
  const CliRun twice = testing::run_cli({"hopkins", path("seqs"), "--method", "default={}", "-o", path("u.md")});
  EXPECT_EQ(twice.status, 1);
  EXPECT_NE(twice.output.find("--method default: a column of that name is already in the table"), std::string::npos)
      << twice.output;
  EXPECT_FALSE(fs::exists(path("u.md")));
}

TEST_F(Cli, UnwritableOutputIsAnError) {
  const CliRun r = run("extract " + chain_csv() + " -o " + path("no/such/dir/model.json"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("cannot"), std::string::npos) << r.output;
}

TEST_F(Cli, SynthWritesTracksAndTruthThatExtractReads) {
  const CliRun r = run("synth --scene chain --frames 120 --sigma 0.5 --elastic 1 --seed 4 -o " + path("scene"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 parts, 2 joints"), std::string::npos) << r.output;
  const auto truth = nlohmann::json::parse(read_text_file(path("scene/truth.json")));
  EXPECT_EQ(truth["scene"], "chain");
  EXPECT_EQ(truth["seed"], 4);
  EXPECT_EQ(truth["frames"], 120);
  EXPECT_EQ(truth["settings"]["noise"]["sigma"], 0.5);
  EXPECT_EQ(truth["joints"].size(), 2u);
  EXPECT_EQ(run("extract " + path("scene/tracks.csv") + " -o " + path("model.json")).status, 0);
  const CliRun overlay = run("overlay " + path("scene/tracks.csv") + " --model " + path("model.json") +
                             " --truth " + path("scene/truth.json") + " --frames 0,119 -o " + path("o.png"));
  ASSERT_EQ(overlay.status, 0) << overlay.output;
  EXPECT_EQ(read_text_file(path("o.png")).substr(1, 3), "PNG");
  // The triangulation is drawn under the parts when the model's settings reproduce its filter
  // (the threshold it records); a model they do not reproduce is drawn without it, and the
  // pictures differ by those edges alone.
  auto model = nlohmann::json::parse(read_text_file(path("model.json")));
  const auto threshold = model["filter"]["threshold"];
  model["filter"]["threshold"] = threshold.get<double>() * 1.5;
  const std::string other = file("other.json", model.dump());
  ASSERT_EQ(run("overlay " + path("scene/tracks.csv") + " --model " + other + " --truth " + path("scene/truth.json") +
                " --frames 0,119 -o " + path("without.png")).status, 0);
  EXPECT_NE(read_text_file(path("without.png")), read_text_file(path("o.png")));
  model["filter"]["threshold"] = threshold;
  ASSERT_EQ(run("overlay " + path("scene/tracks.csv") + " --model " + file("same.json", model.dump()) + " --truth " +
                path("scene/truth.json") + " --frames 0,119 -o " + path("again.png")).status, 0);
  EXPECT_EQ(read_text_file(path("again.png")), read_text_file(path("o.png")));
}

TEST_F(Cli, VideoPathRenderTrackLabelExtractScoreOverlay) {
  // ./run.sh demo's path on a small chain: every command's output read by the next.
  const CliRun synth = run("synth --scene chain -p links=3 --frames 60 --seed 2 -o " + path("s") + " --render " +
                           path("s/video") + " --render-blur 0.5");
  ASSERT_EQ(synth.status, 0) << synth.output;
  EXPECT_TRUE(fs::exists(path("s/video/frames/000059.png")));
  EXPECT_TRUE(fs::exists(path("s/video/labels/000059.png")));
  EXPECT_TRUE(fs::exists(path("s/video/video.avi")));
  const CliRun track = run("track " + path("s/video/frames") + " -o " + path("k.csv"));
  ASSERT_EQ(track.status, 0) << track.output;
  EXPECT_NE(track.output.find("60 frames; tracks started "), std::string::npos) << track.output;
  ASSERT_EQ(run("label " + path("k.csv") + " --truth " + path("s/truth.json") + " --maps " + path("s/video/labels") +
                " -o " + path("kt.json")).status, 0);
  const CliRun extract = run("extract " + path("k.csv") + " -o " + path("m.json"));
  ASSERT_EQ(extract.status, 0) << extract.output;
  const auto metrics = nlohmann::json::parse(run("score " + path("kt.json") + " " + path("m.json")).output);
  EXPECT_EQ(metrics["joints"]["matched"], 2) << metrics.dump();
  const CliRun overlay = run("overlay " + path("k.csv") + " --model " + path("m.json") + " --truth " + path("kt.json") +
                             " --images " + path("s/video/frames") + " --width 320 --height 240 --frames 0,59 -o " +
                             path("o.jpg") + " --video " + path("o.avi"));
  ASSERT_EQ(overlay.status, 0) << overlay.output;
  EXPECT_EQ(read_text_file(path("o.jpg")).substr(0, 2), "\xff\xd8");  // JPEG
  EXPECT_EQ(read_text_file(path("o.avi")).substr(0, 4), "RIFF");
  // MPEG-4 by its extension; a type it cannot write fails before any picture is written.
  const CliRun mp4 = run("overlay " + path("k.csv") + " --model " + path("m.json") + " --frames 0 --video " + path("o.mp4"));
  ASSERT_EQ(mp4.status, 0) << mp4.output;
  EXPECT_EQ(read_text_file(path("o.mp4")).substr(4, 4), "ftyp");  // an ISO media file
  const CliRun gif = run("overlay " + path("k.csv") + " -o " + path("g.png") + " --video " + path("o.gif"));
  EXPECT_EQ(gif.status, 1);
  EXPECT_NE(gif.output.find("o.gif: unknown video type '.gif'"), std::string::npos) << gif.output;
  EXPECT_FALSE(fs::exists(path("g.png")));
  EXPECT_FALSE(fs::exists(path("o.gif")));
  // Bad input: a message, a non-zero exit, nothing written.
  const CliRun none = run("track " + path("no/such/video.avi") + " -o " + path("t.csv"));
  EXPECT_NE(none.status, 0);
  EXPECT_NE(none.output.find("no such file or folder"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(path("t.csv")));
  const CliRun type = run("overlay " + path("k.csv") + " -o " + path("o.xyz"));
  EXPECT_NE(type.status, 0);
  EXPECT_NE(type.output.find("unknown picture type '.xyz'"), std::string::npos) << type.output;
  EXPECT_FALSE(fs::exists(path("o.xyz")));
}

TEST_F(Cli, ScoreReadsTruthAndModelAndRefusesMismatchedOnes) {
  ASSERT_EQ(run("synth --scene chain --frames 100 --sigma 0.5 --seed 2 -o " + path("a")).status, 0);
  ASSERT_EQ(run("synth --scene chain --frames 90 --seed 2 -o " + path("b")).status, 0);
  ASSERT_EQ(run("extract " + path("a/tracks.csv") + " -o " + path("a/model.json")).status, 0);
  const CliRun ok = run("score " + path("a/truth.json") + " " + path("a/model.json"));
  ASSERT_EQ(ok.status, 0) << ok.output;
  const auto metrics = nlohmann::json::parse(ok.output);
  EXPECT_EQ(metrics["joints"]["true"], 2);
  EXPECT_EQ(metrics["grouping"]["parts_true"], 3);
  EXPECT_NE(run("score " + path("a/truth.json") + " " + path("a/model.json") + " --text").output.find("\njoints: true joints 2, "),
            std::string::npos);
  const CliRun bad = run("score " + path("b/truth.json") + " " + path("a/model.json"));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("the model has 100 frames, the truth 90"), std::string::npos) << bad.output;
  const CliRun broken = run("score " + file("t.json", "{\"scene\": 3}") + " " + path("a/model.json"));
  EXPECT_NE(broken.status, 0);
  EXPECT_NE(broken.output.find("t.json.scene: expected a string, got 3"), std::string::npos) << broken.output;
}

TEST_F(Cli, SynthListsScenesWithParameters) {
  const CliRun r = run("synth --list");
  ASSERT_EQ(r.status, 0);
  for (const char* s : {"chain", "finger", "human", "two-objects", "random", "links", "legs"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
  }
}

TEST_F(Cli, SynthRefusesUnknownScenesAndParametersWritingNothing) {
  const std::pair<std::string, std::string> cases[] = {
      {"--scene octopus", "synth --scene: scene: expected one of chain, finger, human, two-objects, random"},
      {"--scene chain -p links=12", "parameter links must be an integer in [2, 8], got 12"},
      {"--scene chain -p legs=1", "has no parameter 'legs'"},
      {"--scene chain -p links", "expects NAME=VALUE"},
      {"--scene chain -p links=two", "expected a number"},
      {"--scene chain --sigma -1", "synth --sigma: sigma: must be in [0, 50], got -1"},
      {"--scene chain --frames 1", "synth --frames: frames: must be in [2, 100000], got 1"},
      {"--scene chain --sliding 2.5", "synth --sliding: sliding: expected an integer, got '2.5'"},
      {"--scene chain --seed -1", "synth --seed: seed: must be in [0, 18446744073709551616), got -1"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = run("synth " + args + " -o " + path("out"));
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("out"))) << args;
  }
}

TEST_F(Cli, OverlayRefusesAModelOfOtherData) {
  ASSERT_EQ(run("extract " + chain_csv() + " -o " + path("model.json")).status, 0);
  const std::string other = file("other.csv", "frame,point,x,y\n0,0,0,0\n0,1,9,0\n0,2,0,9\n1,0,1,0\n1,1,9,1\n1,2,0,8\n");
  const CliRun r = run("overlay " + other + " --model " + path("model.json") + " -o " + path("o.png"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("does not fit"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("o.png")));
  // Of the same size, but naming a point the tracks lack (this aborted in std::map::at).
  auto model = nlohmann::json::parse(read_text_file(path("model.json")));
  model["parts"][0]["points"][0] = 99999;
  const std::string odd = file("odd.json", model.dump());
  const CliRun named = run("overlay " + chain_csv() + " --model " + odd + " -o " + path("o.png"));
  EXPECT_NE(named.status, 0);
  EXPECT_NE(named.output.find("odd.json: parts[0].points names point 99999, which"), std::string::npos)
      << named.output;
  EXPECT_FALSE(fs::exists(path("o.png")));
}

}  // namespace
}  // namespace armature
