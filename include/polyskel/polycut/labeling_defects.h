// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// What the labelling search removes from a valid labelling: the turning points of §2.4.2
/// and, beyond the thesis, the zero-length PolyCube edges (zero_length_boundaries).
///
/// A zero-length edge passes every local criterion of §2.3 and has no turning point, yet no
/// PolyCube realises it (the faces on either side of the edge cannot be embedded). The
/// thesis' search stops at such a labelling; ours counts each zero-length edge as one defect,
/// next to the turning points, so the hill climbing biases around it and the straightening
/// moves (Flip: the plane chart at both ends takes the edge over) remove it. The pipeline
/// (polycut_labeling.h) runs the thesis' search first and counts zero-length edges only if
/// its result has one: searches that never meet one are the thesis' own.

#include <vector>

#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/turning_points.h"

namespace polyskel::polycut {

struct BoundaryDefects {
  int count = 0;             ///< the boundary's turning points, plus one if it is zero-length
  bool zero_length = false;  ///< its PolyCube edge has zero length
  /// Vertices the search works around: the turning vertices, and the middle vertex of a
  /// zero-length boundary.
  std::vector<int> sites;
};

struct LabelingDefects {
  std::vector<BoundaryMonotonicity> monotonicity;  ///< per boundary of the analysis
  std::vector<BoundaryDefects> boundaries;         ///< per boundary of the analysis
  int n_turning_points = 0;
  int n_zero_length_edges = 0;
  [[nodiscard]] int total() const { return n_turning_points + n_zero_length_edges; }
};

/// The defects of every boundary of `analysis`, in order; zero-length edges only when
/// `include_zero_length_edges` (otherwise the thesis' turning points alone).
LabelingDefects find_labeling_defects(const TriMesh& mesh, const ChartAnalysis& analysis,
                                      const TurningPointOptions& options = {},
                                      bool include_zero_length_edges = true);

}  // namespace polyskel::polycut
