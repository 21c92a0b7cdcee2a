// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Skeleton files. The format follows the file extension (case-insensitive):
///  - `.skel`: the thesis author's format (Livesu et al. 2012): a header line
///    `ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST`, then the node count, then one line per
///    node `id x y z radius k n1 .. nk` (0-based ids);
///  - `.cg`: the Starlab / mean-curvature-flow format: `# D:3 NV:n NE:m`, `v x y z` lines,
///    1-based `e i j` lines (no radii; read back as unknown, -1);
///  - `.obj`: polylines, `v x y z` and 1-based `l i j` lines (no radii).
/// Writers go through write_file_atomically and use 17 significant digits, so a round trip
/// is exact.

#include <filesystem>

#include "polyskel/skeleton/skeleton_graph.h"

namespace polyskel::skeleton {

enum class SkeletonFormat { Skel, Cg, Obj };

/// The format of a path from its extension. @throws InvalidInputError for other extensions.
SkeletonFormat skeleton_format_from_path(const std::filesystem::path& path);

/// Writes `graph` in the format given by the extension. @throws InvalidInputError for a bad
/// graph or extension, IoError when the file cannot be written (no partial file is left).
void write_skeleton(const std::filesystem::path& path, const SkeletonGraph& graph);

/// Reads a skeleton in the format given by the extension. @throws IoError naming the file and
/// line for malformed content (bad counts, indices out of range, non-finite numbers).
SkeletonGraph read_skeleton(const std::filesystem::path& path);

}  // namespace polyskel::skeleton
