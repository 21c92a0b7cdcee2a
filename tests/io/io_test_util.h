// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Helpers for the IO tests: a scratch folder per test, writing fixture files, and checking
// that a reader fails with an IoError naming the file (and the line).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

#include <unistd.h>

#include "polyskel/core/error.h"

namespace polyskel::test {

/// A fresh folder under the system temp dir, removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            (std::string("polyskel_io_") + info->test_suite_name() + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  /// Writes `content` verbatim (binary) and returns the path.
  [[nodiscard]] std::filesystem::path write(const std::string& name, const std::string& content) const {
    const auto path = path_ / name;
    std::ofstream out(path, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    return path;
  }

 private:
  std::filesystem::path path_;
};

/// Expects `read` to throw IoError whose message names `path`, contains `fragment`, and
/// (when given) carries `line`.
inline void expect_io_error(const std::function<void()>& read, const std::filesystem::path& path,
                            const std::string& fragment, std::optional<long> line = std::nullopt) {
  try {
    read();
    ADD_FAILURE() << "no IoError for " << path << " (expected '" << fragment << "')";
  } catch (const IoError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    if (line) {
      EXPECT_EQ(error.line(), line) << message;
      EXPECT_NE(message.find(":" + std::to_string(*line) + ":"), std::string::npos) << message;
    }
  }
}

}  // namespace polyskel::test
