// SPDX-License-Identifier: GPL-3.0-or-later
#include "command.h"

#include <cstdio>
#include <iostream>
#include <memory>

#include "polyskel/core/error.h"
#include "polyskel/io/read_mesh.h"

namespace polyskel::cli {

void print_report(bool as_json, const nlohmann::json& report, const std::string& text) {
  if (as_json)
    std::cout << report.dump(2) << '\n';
  else
    std::cout << text;
  std::cout.flush();
}

TriMesh read_input_mesh(const std::filesystem::path& path, bool allow_points) {
  TriMesh mesh = io::read_mesh(path);
  if (!allow_points && mesh.n_faces() == 0)
    throw IoError(path.string(), "no triangles in file (a point set?)");
  return mesh;
}

void ensure_output_folder(const std::filesystem::path& folder) {
  if (folder.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder))
    throw IoError(folder.string(), "cannot create output folder");
}

ProgressCallback progress_callback() {
  static auto bar = std::make_unique<TerminalProgressBar>();
  return bar->callback();
}

}  // namespace polyskel::cli
