// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the skeleton module: the genus the accurate skeleton caps its loops at.

#include "polyskel/core/types.h"

namespace polyskel::skeleton::detail {

/// Sum of the genera of the components of a closed, edge- and vertex-manifold mesh; -1 for any
/// other mesh (open, an edge with more than two faces, a pinched vertex). The same answer as
/// geometry::compute_topology_report's genus under the same conditions, without its other
/// checks (orientation, degenerate faces, duplicates, volume), which cost ~4% of the accurate
/// skeleton on a 50K-face mesh: one sort of the half-edges and two union-finds.
int closed_manifold_genus(const TriMesh& mesh);

}  // namespace polyskel::skeleton::detail
