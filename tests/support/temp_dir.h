// A fresh folder per test (never the working directory), removed when the test ends.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace fxt::testing {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string leaf = info ? std::string(info->test_suite_name()) + "." + info->name() : "fxt";
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("fxtruth-" + leaf + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& leaf) const { return path_ / leaf; }

  // Writes `text` to `leaf` inside the folder and returns its path.
  std::filesystem::path write(const std::string& leaf, const std::string& text) const {
    auto p = path_ / leaf;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

// The project's source folder, for reading the built-in scenes and assets.
inline std::filesystem::path sourceDir() { return FXTRUTH_SOURCE_DIR; }

}  // namespace fxt::testing
