// A fixture with a fresh folder of its own for each test, named after the test and the process
// (two runs of the suite at once, say a build and a sanitizer build, must not share one), removed
// after it.
#pragma once

#include "armature/json.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

namespace armature::testing {

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("armature_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Writes `content` to the folder's `name`; its path.
  std::string file(const std::string& name, const std::string& content) const {
    write_text_file_atomic(path(name), content);
    return path(name);
  }

  std::filesystem::path dir_;
};

}  // namespace armature::testing
