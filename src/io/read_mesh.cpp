// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/io/read_mesh.h"

#include "io/detail/text_cursor.h"

namespace polyskel::io {

TriMesh read_mesh(const std::filesystem::path& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) throw IoError(path.string(), "file not found");
  if (std::filesystem::is_directory(status)) throw IoError(path.string(), "is a folder, not a file");
  const std::string extension = detail::lower_extension(path);
  if (extension == ".obj") return read_obj(path);
  if (extension == ".off") return read_off(path);
  if (extension == ".ply") return read_ply(path);
  if (extension == ".stl") return read_stl(path);
  if (extension == ".xyz") return read_xyz(path);
  throw IoError(path.string(), "unknown mesh format '" + extension +
                                   "' (expected .obj, .off, .ply, .stl or .xyz)");
}

}  // namespace polyskel::io
