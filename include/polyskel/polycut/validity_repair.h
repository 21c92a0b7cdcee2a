// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Local repairs that make a labelling satisfy the validity criteria of §2.3:
/// - corners of valence other than 3 are split as §2.4.1 says: the one-ring of the corner is
///   forced to its most prevalent chart label and the graph cut is re-run around it;
/// - charts with fewer than four neighbours are merged into their neighbours (§2.4.2, end):
///   their label is forbidden on their triangles and the graph cut re-run around them, so
///   the neighbours that fit best absorb them.
/// Forcing is temporary: once a round is solved the masks are lifted again.

#include <cstdint>
#include <vector>

#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/graphcut_labeling.h"

namespace polyskel::polycut {

struct ValidityRepairOptions {
  int max_rounds = 12;  ///< rounds of analysis + local re-cut
  int region_rings = 2; ///< vertex rings around the repaired faces that may change too
};

struct ValidityRepairStats {
  int rounds = 0;
  int corners_split = 0;
  int charts_merged = 0;
  bool valid = false;
};

/// Repairs `labels` in place. `allowed` (may be empty) are permanent masks (frozen charts).
ValidityRepairStats repair_validity(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                    const PolycubeEnergy& problem, Labeling& labels,
                                    const std::vector<std::uint8_t>& allowed,
                                    const ValidityRepairOptions& options = {});

}  // namespace polyskel::polycut
