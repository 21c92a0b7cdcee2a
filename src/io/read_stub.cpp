// SPDX-License-Identifier: GPL-3.0-or-later
// Temporary: replaced by read_ply.cpp, read_stl.cpp, read_xyz.cpp.
#include "polyskel/io/read_mesh.h"
#include "polyskel/core/error.h"
namespace polyskel::io {
TriMesh read_ply(const std::filesystem::path& path) { throw IoError(path.string(), "PLY reader not yet available"); }
TriMesh read_stl(const std::filesystem::path& path) { throw IoError(path.string(), "STL reader not yet available"); }
TriMesh read_xyz(const std::filesystem::path& path) { throw IoError(path.string(), "XYZ reader not yet available"); }
}  // namespace polyskel::io
