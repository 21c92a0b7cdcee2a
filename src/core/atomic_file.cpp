// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>

#include "polyskel/core/error.h"

namespace polyskel {

namespace {
std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  // Hidden, in the same folder (so the rename stays on one file system), unique per process
  // and call. Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(counter.fetch_add(1));
  return path.parent_path() / name;
}
}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, bool binary) {
  const auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw IoError(path.string(), "output folder does not exist");
  const auto temporary = temporary_sibling(path);
  try {
    {
      std::ofstream out(temporary, binary ? std::ios::binary | std::ios::out : std::ios::out);
      if (!out) throw IoError(path.string(), "cannot create file");
      write(out);
      out.flush();
      if (!out) throw IoError(path.string(), "write failed (disk full?)");
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) throw IoError(path.string(), "cannot rename temporary file: " + error.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace polyskel
