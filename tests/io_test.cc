// Trajectories CSV and model JSON.
#include "armature/json.h"
#include "armature/model_json.h"
#include "armature/trajectories_io.h"

#include "armature/synth/analytic.h"

#include <cmath>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <functional>

#include <filesystem>

namespace armature {
namespace {

void expect_parse_error(const std::string& csv, const std::string& needle) {
  try {
    parse_trajectories_csv(csv, "t.csv");
    FAIL() << "expected an error containing '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

const char* kGood =
    "frame,point,x,y\n"
    "0,0,0,0\n0,1,10,0\n0,2,0,10\n"
    "1,0,1,0\n1,1,11,0\n1,2,1,10\n";

TEST(Csv, ReadsRowsInAnyOrder) {
  const std::string shuffled =
      "frame,point,x,y\r\n1,2,1,10\r\n0,1,10,0\r\n\r\n1,0,1,0\r\n0,0,0,0\r\n1,1,11,0\r\n0,2,0,10\r\n";
  const Trajectories a = parse_trajectories_csv(kGood, "a");
  const Trajectories b = parse_trajectories_csv(shuffled, "b");
  EXPECT_EQ(a.num_frames, 2);
  EXPECT_EQ(a.num_points(), 3);
  EXPECT_EQ(a.p_image, b.p_image);
  EXPECT_EQ(a.at(1, 2), Eigen::Vector2d(1, 10));
}

TEST(Csv, KeepsSparsePointIds) {
  const Trajectories t = parse_trajectories_csv(
      "frame,point,x,y\n0,7,0,0\n0,3,10,0\n0,42,0,10\n1,7,1,0\n1,3,11,0\n1,42,1,10\n", "s");
  EXPECT_EQ(t.point_ids, (std::vector<int>{3, 7, 42}));
  EXPECT_EQ(t.at(0, 2), Eigen::Vector2d(0, 10));
}

TEST(Csv, ReadsIncompleteTracksAsUnseenFrames) {
  // Point 2 is lost after frame 0, point 5 starts at frame 1.
  const std::string csv = "frame,point,x,y\n0,0,0,0\n0,1,10,0\n0,2,0,10\n1,0,1,0\n1,1,11,0\n1,5,4,4\n";
  const Trajectories t = parse_trajectories_csv(csv, "gaps");
  ASSERT_FALSE(t.complete());
  EXPECT_EQ(t.point_ids, (std::vector<int>{0, 1, 2, 5}));
  EXPECT_TRUE(t.visible(0, 2));
  EXPECT_FALSE(t.visible(1, 2));
  EXPECT_FALSE(t.visible(0, 3));
  EXPECT_EQ(t.at(1, 3), Eigen::Vector2d(4, 4));
  EXPECT_TRUE(std::isnan(t.at(1, 2).x()));
  EXPECT_EQ(t.seen_frames(0), 2);
  EXPECT_EQ(t.seen_frames(2), 1);
  // Written back without rows where a point is not seen: the same text.
  EXPECT_EQ(trajectories_to_csv(t), csv);
  std::vector<int> dropped;
  const Trajectories whole = complete_tracks(t, &dropped);
  EXPECT_TRUE(whole.complete());
  EXPECT_EQ(whole.point_ids, (std::vector<int>{0, 1}));
  EXPECT_EQ(dropped, (std::vector<int>{2, 5}));
  EXPECT_EQ(whole.at(1, 1), Eigen::Vector2d(11, 0));
}

TEST(Csv, RoundTripsExactly) {
  synth::ChainSceneOptions o;
  o.sigma = 0.7;
  const Trajectories tracks = synth::make_chain(o).tracks;
  const std::string csv = trajectories_to_csv(tracks);
  const Trajectories back = parse_trajectories_csv(csv, "round trip");
  EXPECT_EQ(back.p_image, tracks.p_image);
  EXPECT_EQ(back.point_ids, tracks.point_ids);
  EXPECT_EQ(trajectories_to_csv(back), csv);
}

// What numpy.savetxt(f, rows, delimiter=",", header="frame,point,x,y") writes for a float
// array: a "#" header, every cell as %.18e; then a column of its own after the four, and a comment.
TEST(Csv, ReadsNumpySavetxtOutputExtraColumnsAndComments) {
  auto e = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.18e", v);
    return std::string(buf);
  };
  std::string numpy = "# frame,point,x,y\n";
  const double rows[6][4] = {{0, 0, 0, 0}, {0, 1, 10, 0}, {0, 2, 0, 10}, {1, 0, 1, 0}, {1, 1, 11, 0}, {1, 2, 1, 10}};
  for (const auto& r : rows) numpy += e(r[0]) + "," + e(r[1]) + "," + e(r[2]) + "," + e(r[3]) + "\n";
  const Trajectories good = parse_trajectories_csv(kGood, "good");
  const Trajectories a = parse_trajectories_csv(numpy, "numpy");
  EXPECT_EQ(a.p_image, good.p_image);
  EXPECT_EQ(a.point_ids, good.point_ids);
  const Trajectories b = parse_trajectories_csv(
      "frame,point,x,y,confidence\n# a comment\n0,0,0,0,0.9\n0,1,10,0,1\n0,2,0,10,0.5\n"
      "1,0,1,0,1\n  # another\n1,1,11,0,1\n1,2,1,10,0.7\n", "extra");
  EXPECT_EQ(b.p_image, good.p_image);
  expect_parse_error("frame,point,x,y,confidence\n0,0,0,0\n", "t.csv:2: expected 5 fields (frame,point,x,y, then");
  expect_parse_error("# frame,point,x,yz\n0,0,0,0\n", "t.csv:1: expected the header 'frame,point,x,y'");
  expect_parse_error("frame,point,x,y\n1.5e+00,0,1,2\n", "t.csv:2: frame must be an integer id, got '1.5e+00'");
  expect_parse_error("frame,point,x,y\n0,3e+10,1,2\n", "t.csv:2: point id out of range: '3e+10'");
  expect_parse_error("frame,point,x,y\n0,-1.0,1,2\n", "t.csv:2: point id must be ≥ 0, got -1");
}

TEST(Csv, RejectsMalformedInputNamingFileLineAndField) {
  expect_parse_error("", "t.csv: empty file");
  expect_parse_error("frame,point,x\n0,0,1\n", "t.csv:1: expected the header 'frame,point,x,y'");
  expect_parse_error("frame,point,x,y\n", "no observations");
  expect_parse_error("frame,point,x,y\n0,0,1,2\n0,1,3\n", "t.csv:3: expected 4 fields");
  expect_parse_error("frame,point,x,y\n0,0,1,2,5\n", "t.csv:2: expected 4 fields");
  expect_parse_error("frame,point,x,y\n0,0,abc,2\n", "t.csv:2: x must be a number of pixels, got 'abc'");
  expect_parse_error("frame,point,x,y\n0,0,1,2px\n", "t.csv:2: y must be a number");
  expect_parse_error("frame,point,x,y\n0,-1,1,2\n", "t.csv:2: point id must be ≥ 0, got -1");
  expect_parse_error("frame,point,x,y\n-3,0,1,2\n", "t.csv:2: frame id must be ≥ 0");
  expect_parse_error("frame,point,x,y\n0.5,0,1,2\n", "t.csv:2: frame must be an integer id");
  expect_parse_error("frame,point,x,y\n0,0,nan,2\n", "t.csv:2: x must be finite");
  expect_parse_error("frame,point,x,y\n0,0,1,inf\n", "t.csv:2: y must be finite");
  expect_parse_error("frame,point,x,y\n0,0,1,2\n0,0,3,4\n", "t.csv:3: point 0 at frame 0 was already given on line 2");
  expect_parse_error("frame,point,x,y\n0,0,0,0\n0,1,1,1\n0,2,2,0\n", "t.csv: need at least 2 frames");
  // Frame ids far beyond what the rows can fill are refused before any table of points × frames
  // is made (these once took 377 MB, threw bad_alloc, overflowed an int).
  for (const char* frame : {"1000000", "100000000", "2147483647"}) {
    expect_parse_error(std::string("frame,point,x,y\n0,0,0,0\n0,1,10,0\n0,2,0,10\n") + frame + ",0,1,1\n",
                       "t.csv: 4 observations of 3 points over frames 0.." + std::string(frame) + " fill ");
  }
  expect_parse_error("frame,point,x,y\n0,0,1,2\n2147483648,0,1,2\n", "t.csv:3: frame id out of range: '2147483648'");
}

TEST(Csv, LargeFilesReportTheirFirstErrorWhateverTheThreads) {
  // Over 1 MiB, so the text is parsed in chunks; errors at lines 30001 and 60001.
  std::string csv = "frame,point,x,y\n";
  for (int t = 0; t < 20000; ++t) {
    for (int i = 0; i < 3; ++i) csv += std::to_string(t) + "," + std::to_string(i) + ",1234.5678901," + std::to_string(i * 10) + ".25\n";
  }
  const Trajectories good = parse_trajectories_csv(csv, "big.csv", 2);
  EXPECT_EQ(good.num_frames, 20000);
  EXPECT_EQ(good.p_image, parse_trajectories_csv(csv, "big.csv", 1).p_image);
  std::string bad = csv;
  const size_t at = [&] {
    size_t pos = 0;
    for (int line = 1; line < 30001; ++line) pos = bad.find('\n', pos) + 1;
    return pos;
  }();
  bad.replace(at, bad.find('\n', at) - at, "9999,1,oops,2");
  const size_t later = bad.size() - 20;
  bad.replace(bad.rfind('\n', later) + 1, bad.find('\n', later) - bad.rfind('\n', later) - 1, "1,1,1,x");
  for (int threads : {1, 2, 3}) {
    try {
      parse_trajectories_csv(bad, "big.csv", threads);
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("big.csv:30001: x must be a number"), std::string::npos) << e.what();
    }
  }
  // The reader's passes check fields and ids first, coordinates second: the first error in file
  // order is still the one reported, a parse error before any repeated row, and a repeated row
  // names the line that gave it first, across chunks.
  auto replace_line = [](std::string text, int line, const std::string& with) {
    size_t pos = 0;
    for (int l = 1; l < line; ++l) pos = text.find('\n', pos) + 1;
    return text.replace(pos, text.find('\n', pos) - pos, with);
  };
  auto error_of = [](const std::string& text, int threads) {
    try {
      parse_trajectories_csv(text, "big.csv", threads);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string coordinate_then_fields = replace_line(replace_line(csv, 100, "33,0,1,y"), 50000, "16665,1,2");
  const std::string repeated = replace_line(csv, 59000, "1,2,0,0");  // line 7 gave frame 1, point 2
  const std::string repeated_then_coordinate = replace_line(repeated, 59500, "19832,2,0,zero");
  for (int threads : {1, 2, 3}) {
    EXPECT_EQ(error_of(coordinate_then_fields, threads), "big.csv:100: y must be a number of pixels, got 'y'");
    EXPECT_EQ(error_of(repeated, threads), "big.csv:59000: point 2 at frame 1 was already given on line 7");
    EXPECT_EQ(error_of(repeated_then_coordinate, threads), "big.csv:59500: y must be a number of pixels, got 'zero'");
  }
  // Incomplete tracks read alike whatever the threads.
  const std::string gap = replace_line(csv, 40000, "# frame 13332, point 2 not seen");
  const Trajectories one = parse_trajectories_csv(gap, "big.csv", 1), two = parse_trajectories_csv(gap, "big.csv", 2);
  EXPECT_FALSE(two.visible(13332, 2));
  EXPECT_EQ(one.seen, two.seen);
  EXPECT_EQ(std::memcmp(one.p_image.data(), two.p_image.data(), one.p_image.size() * sizeof(one.p_image[0])), 0);
}

TEST(Csv, ReadingAMissingFileNamesIt) {
  try {
    read_trajectories_csv("/nonexistent/tracks.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tracks.csv: cannot open"), std::string::npos);
  }
}

TEST(ModelJson, HasEveryFieldOfTheFormat) {
  synth::ChainSceneOptions o;
  const Model model = extract(synth::make_chain(o).tracks, {});
  const auto j = model_to_json(model);
  for (const char* key : {"frames", "points", "objects", "options", "parts", "joints", "tree",
                          "unassigned", "timings"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["frames"], o.frames);
  EXPECT_EQ(j["options"]["eps_r"], 15.0);
  EXPECT_EQ(j["options"]["criterion"], "part-signal");
  EXPECT_EQ(j["options"]["min_triangles"], 4);
  ASSERT_EQ(j["parts"].size(), 2u);
  for (const char* key : {"id", "object", "points", "triangles"}) EXPECT_TRUE(j["parts"][0].contains(key));
  ASSERT_EQ(j["joints"].size(), 1u);
  const auto& joint = j["joints"][0];
  EXPECT_EQ(joint["parts"].get<std::vector<int>>(), (std::vector<int>{0, 1}));
  EXPECT_EQ(joint["track"].size(), static_cast<size_t>(o.frames));
  EXPECT_EQ(joint["local"]["a"].size(), 2u);
  EXPECT_EQ(joint["local"]["b"].size(), 2u);
  EXPECT_TRUE(j["tree"].is_array());
  EXPECT_TRUE(j["unassigned"].is_array());
  EXPECT_FALSE(model_to_json(model, false).contains("timings"));
}

// The names in `dir`, sorted.
std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Files, AtomicWriteLeavesNothingOnFailure) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("armature_io_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  write_text_file_atomic(path, "hello\n");
  EXPECT_EQ(read_text_file(path), "hello\n");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"out.txt"});  // no temporary left
  EXPECT_THROW(write_text_file_atomic((dir / "missing" / "out.txt").string(), "x"), Error);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  // A directory is refused by name.
  try {
    write_text_file_atomic(dir.string(), "x");
    ADD_FAILURE() << "a directory was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_text_file_atomic("", "x"), Error);
  fs::remove_all(dir);
}

TEST(Files, AtomicWriteNeverFollowsAPlantedLinkNorReplacesADevice) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("armature_io_links_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The old predictable temporary, planted as a link to a victim: the victim is untouched.
  const std::string victim = (dir / "victim").string(), out = (dir / "out.json").string();
  write_text_file_atomic(victim, "keep\n");
  fs::create_symlink(victim, out + ".partial");
  write_text_file_atomic(out, "model\n");
  EXPECT_EQ(read_text_file(victim), "keep\n");
  EXPECT_EQ(read_text_file(out), "model\n");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out)));
  // A link as the target: the file it names is replaced, the link stays a link.
  const std::string link = (dir / "link.json").string();
  fs::create_symlink(victim, link);
  write_text_file_atomic(link, "through\n");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(read_text_file(victim), "through\n");
  // A device is written, not replaced by a file.
  write_text_file_atomic("/dev/null", "nothing\n");
  EXPECT_TRUE(fs::is_character_file(fs::status("/dev/null")));
  // A temporary that a killed writer left (its process is gone) goes at the next write; one of a
  // live process stays.
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  ASSERT_GT(gone, 0);
  waitpid(gone, nullptr, 0);
  const std::string stale = (dir / (".out.json.partial-" + std::to_string(gone) + "-abcdef")).string();
  const std::string live = (dir / (".out.json.partial-" + std::to_string(getpid()) + "-abcdef")).string();
  write_text_file_atomic(stale, "old");
  write_text_file_atomic(live, "mine");
  write_text_file_atomic(out, "again\n");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace armature

namespace armature {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Json, ReadersRefuseOverflowDeepNestingAndInexactIntegers) {
  EXPECT_NE(error_of([] { parse_json("{\"a\": 1e999}", "n.json"); }).find("n.json: a number out of range"),
            std::string::npos);
  const std::string deep = "{\"a\":" + std::string(1000000, '[') + std::string(1000000, ']') + "}";
  EXPECT_EQ(error_of([&] { parse_json(deep, "d.json"); }), "d.json: nested deeper than 64 levels (at byte 69)");
  // Brackets inside strings are text, not nesting.
  EXPECT_EQ(parse_json("{\"a\": \"" + std::string(100, '[') + "\\\"\"}", "s.json")["a"].get<std::string>().size(), 101u);
  const Json j = parse_json(
      R"({"big": 4294967297, "frac": 60.7, "whole": 60.0, "neg": -1, "huge": 1e300, "track": [[1, 2, 3]], "ok": [[1, 2]]})",
      "f.json");
  EXPECT_EQ(error_of([&] { json_field<int>(j, "big", "f.json"); }),
            "f.json.big: expected an integer in [-2147483648, 2147483647], got 4294967297");
  EXPECT_EQ(error_of([&] { json_field<int>(j, "frac", "f.json"); }),
            "f.json.frac: expected an integer in [-2147483648, 2147483647], got 60.7");
  EXPECT_EQ(json_field<int>(j, "whole", "f.json"), 60);
  EXPECT_EQ(error_of([&] { json_field<uint64_t>(j, "neg", "f.json"); }),
            "f.json.neg: expected an integer in [0, 18446744073709551615], got -1");
  EXPECT_NE(error_of([&] { json_field<int64_t>(j, "huge", "f.json"); }).find("got 1e+300"), std::string::npos);
  EXPECT_EQ(error_of([&] { json_track(j, "track", 1, "f.json"); }), "f.json.track[0]: expected an array of 2, got [1,2,3]");
  EXPECT_EQ(json_track(j, "ok", 1, "f.json")[0], Eigen::Vector2d(1, 2));
  EXPECT_EQ(error_of([&] { json_field<std::string>(j, "ok", "f.json"); }), "f.json.ok: expected a string, got [[1,2]]");
}

}  // namespace
}  // namespace armature
