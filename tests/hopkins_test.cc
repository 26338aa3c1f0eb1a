// Reading Hopkins 155 MAT files (../shared/data/hopkins155 beside the repository).
#include "armature/eval/hopkins.h"

#include "armature/eval/score.h"
#include "armature/io.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace armature::eval {
namespace {

const std::string kDir = std::string(ARMATURE_SOURCE_DIR) + "/../shared/data/hopkins155";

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

TEST(Hopkins, LabelAgreementWithTheMotionGroups) {
  const HopkinsSequence seq = read_hopkins_dir(kDir).front();
  // The groups themselves score 0; everything unassigned scores 1.
  EXPECT_EQ(compare_labels(seq.labels, seq.labels).misclassification, 0.0);
  EXPECT_EQ(compare_labels(seq.labels, std::vector<int>(seq.labels.size(), -1)).misclassification, 1.0);
}

}  // namespace
}  // namespace armature::eval
