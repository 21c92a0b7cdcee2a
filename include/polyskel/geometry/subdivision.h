// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// 1-to-4 midpoint subdivision: every triangle split at its edge midpoints. The geometry is
/// unchanged (exact on planar faces), which is what refining a coarse CAD tessellation needs.

#include "polyskel/core/types.h"

namespace polyskel::geometry {

/// Input vertices keep their indices; each edge adds one midpoint vertex; face f becomes
/// faces 4f..4f+3 (corner triangles at F(f,0), F(f,1), F(f,2), then the middle one).
TriMesh subdivide_midpoint(const TriMesh& mesh);

}  // namespace polyskel::geometry
