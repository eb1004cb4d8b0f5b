#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gtest/gtest.h"

namespace ge::testing {

/// A fresh folder per test, removed afterwards; files written into it by name.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The pid keeps two test runs on one machine (two checkouts) out of each other's way.
    path_ = std::filesystem::temp_directory_path() /
            (std::string("ge_") + info->test_suite_name() + "_" + info->name() + "_" +
             std::to_string(getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// The shared real test data, by its path relative to the project root.
inline std::string SharedData(const std::string& relative) {
  return (std::filesystem::path(GE_SOURCE_DIR) / ".." / "shared" / "data" / relative)
      .lexically_normal()
      .string();
}

}  // namespace ge::testing
