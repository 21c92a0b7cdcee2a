// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Reading result files into a picture (render::PictureContent): shared by `render`, `view`
/// and the `--png` / `--glb` flags of the other subcommands. File glue only; the drawing is
/// in polyskel/render/result_picture.h.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "polyskel/render/result_picture.h"
#include "polyskel/skeleton/skeleton_graph.h"

namespace polyskel::cli {

/// The renderer's copy of a skeleton.
render::SkeletonLayer skeleton_layer(const skeleton::SkeletonGraph& graph);

/// Adds one input file: a surface mesh (.obj .off .ply .stl) or a volume (.mesh .vtk: hexes
/// drawn by scaled Jacobian, tets by their boundary, a surface-only file as a surface).
void add_picture_input(render::PictureContent& content, const std::filesystem::path& path);

/// Writes `stem`.png and/or `stem`.glb of `content` (default picture options).
void write_result_files(const std::filesystem::path& stem, const render::PictureContent& content, bool png, bool glb);

}  // namespace polyskel::cli
