// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Absorption of tiny charts before the PolyCube (volume side of issue 3): a chart of a few
/// triangles becomes one of its neighbours' labels when the labelling stays valid (chart_analysis.h:
/// no opposite neighbours, >= 4 neighbours per chart, corners of valence 3), its boundaries gain
/// no turning point (turning_points.h) and no zero-length PolyCube edge, and a labelling some
/// PolyCube realises stays so (polycube_realisability, polycube_edge_orientation.h). Why: the PolyCube face of such a chart is a sliver whose
/// four bounding planes the hard positioning (polycube_positioning.h) cannot always order (the
/// chain orders read on the soft solution and on the input conflict), so it comes out mirrored
/// and the map folds over it (bunny_loopycuts: 4-triangle charts, 53 flipped map triangles).
///
/// Not in the thesis (§2.4 produces the labelling, §2.5 assumes it embeddable). Candidates are
/// tried smallest first, alone then with their small neighbours; for each, the labels around in
/// order of the longest shared boundary.

#include "polyskel/core/types.h"
#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut {

struct SmallChartAbsorptionOptions {
  bool enabled = true;
  /// Charts of at most this many triangles are candidates (bunny_loopycuts: the unorderable
  /// charts have 4). 0 disables.
  int max_faces = 8;
  /// ... and of at most this fraction of the surface area (a coarse mesh's real features, such
  /// as the 8-triangle steps of a small staircase, are not tiny).
  double max_area_fraction = 0.005;
  /// When a tiny chart cannot go alone, it is tried with its neighbours of at most this many
  /// triangles and this fraction of the area (a tiny box-like bump: cap and sides go together).
  int group_max_faces = 32;
  double group_max_area_fraction = 0.02;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct SmallChartAbsorptionStats {
  int n_candidates = 0;  ///< charts at or below max_faces and max_area_fraction in the input labelling
  int n_absorbed = 0;    ///< charts relabelled (tiny ones and the small neighbours that went with them)
};

/// Relabels tiny charts of `labels` in place; a valid labelling stays valid and no boundary gains
/// turning points. @pre mesh closed and edge-manifold; labels in [0, 6).
SmallChartAbsorptionStats absorb_small_charts(const TriMesh& mesh, Labeling& labels,
                                              const SmallChartAbsorptionOptions& options = {});

}  // namespace polyskel::polycut
