// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "polyskel/core/error.h"

namespace fs = std::filesystem;

namespace {
fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("polyskel_test_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(AtomicFile, writes_complete_file) {
  const auto folder = fresh_folder("atomic_ok");
  polyskel::write_text_atomically(folder / "a.txt", "hello\n");
  EXPECT_EQ(slurp(folder / "a.txt"), "hello\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
}

TEST(AtomicFile, failed_writer_leaves_nothing_and_keeps_old_file) {
  const auto folder = fresh_folder("atomic_fail");
  polyskel::write_text_atomically(folder / "a.txt", "old");
  EXPECT_THROW(polyskel::write_file_atomically(folder / "a.txt",
                                               [](std::ostream& out) {
                                                 out << "half";
                                                 throw polyskel::InvalidInputError("boom");
                                               }),
               polyskel::InvalidInputError);
  EXPECT_EQ(slurp(folder / "a.txt"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
}

TEST(AtomicFile, missing_folder_is_an_io_error) {
  EXPECT_THROW(polyskel::write_text_atomically("/nonexistent_polyskel_dir/x.txt", "x"),
               polyskel::IoError);
}
