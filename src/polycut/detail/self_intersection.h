// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Self-intersection test of a triangle mesh, run before TetGen: Debian's TetGen 1.5.0 frees its
/// memory pools twice when it aborts on a self-intersection (the process crashes instead of the
/// documented exception), so intersecting input must be refused before it reaches TetGen.

#include <optional>
#include <utility>

#include "polyskel/core/types.h"

namespace polyskel::polycut::detail {

/// A pair of triangles that cross (an edge of one passes strictly through the other), or nothing.
/// Touching and coplanar contacts are not reported. Uniform-grid broad phase, O(n) for meshes
/// with even triangle sizes.
std::optional<std::pair<int, int>> find_self_intersection(const TriMesh& mesh);

}  // namespace polyskel::polycut::detail
