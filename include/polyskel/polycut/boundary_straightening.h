// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Beyond the thesis: resolving turning points by straightening the boundary that carries
/// them, a local move the hill climbing of §2.4.2 does not have.
///
/// Most turning points left after the hill climbing are wiggles: the boundary between charts
/// A and B doubles back along its axis over a few triangles. The hill climbing can only push
/// the fidelity of whole axes around them, which moves every boundary nearby and trades one
/// turning point for another. Here the faces of A and B near the turning point are re-cut
/// between the two labels alone, with the compactness of Eq. 2.1 raised, so the min cut runs
/// straight between the points where the boundary leaves the region: a straight boundary
/// does not double back. A move is kept only if the labelling stays valid, keeps its charts
/// (no chart created; small ones may be absorbed) and has fewer turning points in total;
/// otherwise it is undone. Regions grow (several radii) until one works.

#include <cstdint>
#include <vector>

#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/graphcut_labeling.h"
#include "polyskel/polycut/turning_points.h"

namespace polyskel::polycut {

struct BoundaryStraighteningOptions {
  /// Region radii around each turning point, in mean edge lengths, tried in order.
  std::vector<double> radii_in_edges = {3.0, 6.0, 12.0};
  /// Factors on the compactness c of Eq. 2.1 inside the region, tried in order (for each
  /// radius): larger pulls the boundary straighter and further from the fidelity optimum.
  std::vector<double> compactness_factors = {3.0, 10.0};
  int max_passes = 3;  ///< sweeps over the non-monotone boundaries while any move succeeds
  /// Also the moves that re-cut every chart near the turning point (corners move, flips,
  /// dissolving); false: only the two-chart straightening.
  bool corner_moves = true;
};

struct BoundaryStraighteningResult {
  int moves_tried = 0;
  int moves_kept = 0;
  int turning_points_before = 0;
  int turning_points_after = 0;
};

/// Straightens the non-monotone boundaries of `labels` in place. Faces whose `allowed`
/// mask (may be empty: no constraint) excludes either label of a boundary never change.
/// Deterministic: boundaries and moves are visited in a fixed order.
BoundaryStraighteningResult straighten_turning_points(const TriMesh& mesh,
                                                      const geometry::MeshAdjacency& adjacency,
                                                      const PolycubeEnergy& problem, Labeling& labels,
                                                      const std::vector<std::uint8_t>& allowed,
                                                      const TurningPointOptions& turning_points = {},
                                                      const BoundaryStraighteningOptions& options = {});

}  // namespace polyskel::polycut
