// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Mesh readers for the formats people already use. Every reader validates what it reads:
/// malformed, truncated or empty files, NaN/Inf coordinates and out-of-range indices throw
/// IoError naming the file and, for text formats, the line. Polygons are fan-triangulated
/// (0,k,k+1), in file order, the convention of the external checkers and peers.

#include <filesystem>

#include <optional>

#include "polyskel/core/types.h"
#include "polyskel/io/face_colors.h"

namespace polyskel::io {

/// Reads a mesh or point set, choosing the reader from the extension (case-insensitive):
/// .obj, .off, .ply (ascii, binary little/big endian), .stl (ascii or binary; coincident
/// vertices welded exactly), .xyz (points, optional normals ignored). F is empty for point
/// sets (.xyz, a .ply without faces). @throws IoError
TriMesh read_mesh(const std::filesystem::path& path);

TriMesh read_obj(const std::filesystem::path& path);
TriMesh read_off(const std::filesystem::path& path);
TriMesh read_ply(const std::filesystem::path& path);
/// read_ply that also returns the per-face red/green/blue properties when the file has them
/// (integer 0..255, or float 0..1 scaled to 0..255; a fan-triangulated polygon's triangles
/// share its colour); `face_colors` is reset otherwise.
TriMesh read_ply(const std::filesystem::path& path, std::optional<FaceColors>& face_colors);
TriMesh read_stl(const std::filesystem::path& path);
TriMesh read_xyz(const std::filesystem::path& path);

}  // namespace polyskel::io
