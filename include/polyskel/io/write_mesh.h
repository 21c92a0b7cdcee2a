// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Mesh writers. All writes are atomic (temporary file, then rename) and use round-trip
/// precision (%.17g) for coordinates in text formats.

#include <filesystem>
#include <optional>

#include "polyskel/core/types.h"
#include "polyskel/io/face_colors.h"

namespace polyskel::io {

/// Writes by extension: .obj, .off, .ply (binary little endian), .stl (binary). @throws IoError
void write_mesh(const std::filesystem::path& path, const TriMesh& mesh);

void write_obj(const std::filesystem::path& path, const TriMesh& mesh);
void write_off(const std::filesystem::path& path, const TriMesh& mesh);
/// PLY, binary little endian unless `ascii`; with `face_colors`, faces carry red/green/blue.
void write_ply(const std::filesystem::path& path, const TriMesh& mesh,
               const std::optional<FaceColors>& face_colors = std::nullopt, bool ascii = false);
void write_stl(const std::filesystem::path& path, const TriMesh& mesh);

}  // namespace polyskel::io
