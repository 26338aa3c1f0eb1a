// Reading Hopkins 155 MAT files (the articulated subset, shipped in tests/data/hopkins155).
#include "armature/eval/hopkins.h"

#include "armature/eval/score.h"
#include "armature/json.h"
#include "armature/ssc.h"
#include "armature/trajectories_io.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace armature::eval {
namespace {

const std::string kDir = std::string(ARMATURE_SOURCE_DIR) + "/tests/data/hopkins155";

TEST(Hopkins, ReadsTheArticulatedSubset) {
  const std::vector<HopkinsSequence> all = read_hopkins_dir(kDir);
  ASSERT_EQ(all.size(), 14u);
  const HopkinsSequence& arm = all.front();
  EXPECT_EQ(arm.name, "arm");
  EXPECT_EQ(arm.tracks.num_points(), 77);
  EXPECT_EQ(arm.tracks.num_frames, 30);
  EXPECT_EQ(arm.groups, 2);
  int three = 0;
  for (const HopkinsSequence& s : all) {
    three += s.groups == 3;
    // Pixel coordinates of a 640 × 480 video.
    for (const auto& p : s.tracks.p_image) {
      EXPECT_GT(p.x(), -50);
      EXPECT_LT(p.x(), 700);
    }
  }
  EXPECT_EQ(three, 2);  // articulated, two_cranes
}

TEST(Hopkins, SscMatchesItsReferenceFiguresOnTheArticulatedSubset) {
  // The bar: within 1 point of the independent implementation's means (PROVENANCE.md:
  // 1.38 % on the 11 two-group and 1.59 % on the 2 three-group sequences; dancing is not one of
  // the 155).
  double sum[4] = {0, 0, 0, 0};
  int count[4] = {0, 0, 0, 0};
  for (const HopkinsSequence& s : read_hopkins_dir(kDir)) {
    if (s.name == "dancing") continue;
    const std::vector<int> labels = ssc_labels(s.tracks, s.groups);
    sum[s.groups] += compare_labels(s.labels, labels).misclassification;
    ++count[s.groups];
  }
  ASSERT_EQ(count[2], 11);
  ASSERT_EQ(count[3], 2);
  EXPECT_LE(sum[2] / count[2], 0.0138 + 0.01);
  EXPECT_LE(sum[3] / count[3], 0.0159 + 0.01);
}

TEST(Hopkins, BadFilesAreNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "armature_hopkins_test";
  std::filesystem::create_directories(dir / "junk");
  write_text_file_atomic((dir / "junk" / "junk_truth.mat").string(), "not a MAT file");
  try {
    read_hopkins_dir(dir.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("junk_truth.mat"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
  EXPECT_THROW(read_hopkins_dir(dir.string()), Error);
}

// The hostile files of the fuzz corpus (tests/fuzz/make_mat_seeds.py): each refused by name.
TEST(Hopkins, HostileFilesAreRefusedWithTheirReason) {
  const std::string dir = std::string(ARMATURE_SOURCE_DIR) + "/tests/fuzz/corpus/hopkins/";
  const std::pair<const char*, const char*> cases[] = {
      // Checked before inflating: the file is 238 bytes.
      {"claims_huge_z.mat", "claims_huge_z.mat: byte 128: variable 'y' holds 300000000 values, more than 150000000 (the reader's limit)"},
      // Once NaN positions: matio left the 18 missing values zero.
      {"short_data.mat", "short_data.mat: byte 128: variable 'y' holds 48 bytes of data for 24 values of 8 bytes"},
      // Found by the fuzzer: matio allocated 4.3 GB for this 304-byte file's first variable.
      {"oom-rank-in-compressed-header.mat", "oom-rank-in-compressed-header.mat: byte 128: an element of 224 bytes, the file has 168 left"},
      // Once a SIGSEGV (the largest of no labels).
      {"no_points.mat", "no_points.mat: 'y' holds no points or no frames"},
      // Once groups = -2147483648.
      {"label_1e300.mat", "label_1e300.mat: 's' label of point 0 must be an integer in [1, 3]"},
  };
  for (const auto& [name, message] : cases) {
    try {
      read_hopkins_mat(dir + name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(Hopkins, LabelAgreementWithTheMotionGroups) {
  const HopkinsSequence seq = read_hopkins_dir(kDir).front();
  // The groups themselves score 0; everything unassigned scores 1.
  EXPECT_EQ(compare_labels(seq.labels, seq.labels).misclassification, 0.0);
  EXPECT_EQ(compare_labels(seq.labels, std::vector<int>(seq.labels.size(), -1)).misclassification, 1.0);
}

TEST(Hopkins, EveryTrackReaderTakesAMatFile) {
  const std::string arm = kDir + "/arm/arm_truth.mat";
  const HopkinsMat mat = read_hopkins_mat(arm);
  const Trajectories tracks = read_trajectories(arm);
  EXPECT_EQ(tracks.point_ids, mat.tracks.point_ids);
  EXPECT_EQ(tracks.p_image, mat.tracks.p_image);
  // Through the CSV and back, the same positions bit for bit.
  const std::string csv = (std::filesystem::temp_directory_path() / "armature_arm.csv").string();
  write_trajectories_csv(tracks, csv);
  EXPECT_EQ(read_trajectories(csv).p_image, tracks.p_image);
  std::filesystem::remove(csv);
  try {
    read_trajectories(kDir + "/arm/description.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("description.txt: unknown kind of trajectory file '.txt'"), std::string::npos)
        << e.what();
  }
}

TEST(Hopkins, AMatFileIsATruthToScoreAgainst) {
  const std::string arm = kDir + "/arm/arm_truth.mat";
  const synth::Truth truth = read_truth(arm);
  const HopkinsMat mat = read_hopkins_mat(arm);
  ASSERT_EQ(truth.points.size(), mat.labels.size());
  EXPECT_EQ(static_cast<int>(truth.parts.size()), mat.groups);
  EXPECT_TRUE(truth.joints.empty());
  const Model model = extract(mat.tracks, ExtractOptions{});
  std::vector<int> found(mat.labels.size(), -1);
  for (const ModelPart& p : model.parts) {
    for (int id : p.points) found[id] = p.id;
  }
  const Metrics m = score(truth, model);
  EXPECT_DOUBLE_EQ(m.grouping.misclassification, compare_labels(mat.labels, found).misclassification);
  EXPECT_EQ(m.joints.true_joints, 0);
}

}  // namespace
}  // namespace armature::eval
