// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Boundary refinement, thesis §2.4.3 "Boundary optimization" (Eq. 2.5): once the hill
/// climbing has a valid, monotone labelling, its boundaries are re-cut on the tentative
/// PolyCube (the deformed surface of Eq. 2.4) so that they follow their PolyCube edges' axes,
/// with the chart structure kept.
///
/// On the deformed geometry U:
///   F_t(s)    = 1 - exp(-((n'_t . s - 1) / sigma_F)^2 / 2)                       (2.2 on U)
///   C_pq(s_p, s_q) = 1 - exp(-((e_pq . d - 1) / sigma_A)^2 / 2)  if s_p != s_q     (2.5)
/// where d is the direction of the boundary between the labels s_p and s_q, signed by the
/// order of its two corners along its axis on U (chart s_p on its left), and e_pq the unit
/// edge between p and q oriented the same way (p on its left). An edge along its PolyCube
/// edge costs nothing to cut, an edge across it costs the most: the cut follows the axis.
///
/// Moves, each on a small part of the labelling (§2.4.3):
///  - chart pairs: the two charts of a boundary are re-cut between their two labels; faces
///    that touch a third chart stay, so no other boundary moves;
///  - corner triplets: the faces of the corner's three charts within a third of its shortest
///    boundary (`corner_radius_fraction`) are re-cut among the three labels.
/// A move that changes the chart structure (charts, their adjacency, corners), validity, or
/// adds a turning point or a zero-length edge is rolled back.
///
/// Choices the thesis leaves open: sigma_A is not given (we use Eq. 2.3's 0.25); F and C are
/// weighted by the deformed triangle's area and the deformed edge's length relative to their
/// means (as our Eq. 2.1, graphcut_labeling.h); a corner's three-label re-cut is solved by
/// alpha-expansion with the non-submodular pair terms truncated [RKAT08], so a move never
/// raises the energy; one round visits every pair, then every corner.

#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/polycut/labeling.h"
#include "polyskel/polycut/turning_points.h"

namespace polyskel::polycut {

struct BoundaryRefinementOptions {
  /// Whether run_polycube_volume refines (refine_boundaries itself always does). Off by
  /// default: measured on main (session 6, docs/polycut_volume.md) it lowers the map's
  /// distortion a little on the bunny (and its worst hex 0.070 -> 0.072) but costs the rocker
  /// arm's worst hex 0.399 -> 0.312 and its Hausdorff 0.93 -> 1.03%.
  bool enabled = false;
  double compactness = 3.0;              ///< c of Eq. 2.1, as in the labelling
  double fidelity_sigma = 0.2;           ///< sigma_F of Eq. 2.2, on the deformed normals
  double alignment_sigma = 0.25;         ///< sigma_A of Eq. 2.5 (not given: Eq. 2.3's value)
  double corner_radius_fraction = 1.0 / 3.0;  ///< §2.4.3: a third of the shortest boundary
  int n_rounds = 2;                      ///< passes over every pair and every corner
  TurningPointOptions turning_points;    ///< monotonicity detector of the roll-back test
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct BoundaryRefinementResult {
  int pair_moves_kept = 0;
  int corner_moves_kept = 0;
  int moves_rolled_back = 0;  ///< changed the chart structure, validity or the defects
  int faces_relabelled = 0;   ///< faces whose label differs from the input's at the end
  /// Length-weighted mean angle (degrees) between the boundary edges on the deformed surface
  /// and their PolyCube edge's axis, before and after.
  double misalignment_before_deg = 0.0;
  double misalignment_after_deg = 0.0;
  /// The pipeline did not use the result (run_polycube_volume: its chart chords could not be
  /// split without a self-intersection).
  bool dropped = false;
};

/// Refines `labels` (a valid labelling of `surface`) in place. `deformed` holds the positions
/// of the surface's vertices on the tentative PolyCube (#V x 3, e.g. the first rows of
/// deform_towards_polycube's result). Deterministic.
/// @throws InvalidInputError on mismatched sizes.
BoundaryRefinementResult refine_boundaries(const TriMesh& surface, const Eigen::MatrixX3d& deformed,
                                           Labeling& labels, const BoundaryRefinementOptions& options = {});

}  // namespace polyskel::polycut
