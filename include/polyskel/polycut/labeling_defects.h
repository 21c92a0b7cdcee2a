// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// What the labelling search removes from a valid labelling: the turning points of §2.4.2
/// and, beyond the thesis, the zero-length PolyCube edges (zero_length_boundaries) and the
/// faces and corners no PolyCube can embed (polycube_realisability).
///
/// A zero-length edge passes every local criterion of §2.3 and has no turning point, yet no
/// PolyCube realises it (the faces on either side of the edge cannot be embedded). The
/// thesis' search stops at such a labelling; ours counts each zero-length edge as one defect,
/// next to the turning points, so the hill climbing biases around it and the straightening
/// moves (Flip: the plane chart at both ends takes the edge over) remove it. The pipeline
/// (polycut_labeling.h) runs the thesis' search first and counts zero-length edges only if
/// its result has one: searches that never meet one are the thesis' own.
///
/// A labelling can also be valid, monotone and free of zero-length edges and still have no
/// PolyCube: no order of its planes turns every face polygon as an embedded face (a small
/// four-sided chart whose neighbours force it mirrored, a face whose walk turns 0 instead of
/// 360 degrees). Counted the same way (one defect per wrong face or corner, at the corners
/// that make it wrong, polycube_edge_orientation.h), a third search removes those; the
/// pipeline runs it only when the first two end on such a labelling.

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
  /// Faces and corners the best plane order found leaves unembeddable (0 unless counted).
  int n_unrealisable = 0;
  /// Corners the search works around for them (PolycubeEdgeOrientation::defect_sites).
  std::vector<int> unrealisable_sites;
  /// Charts whose face polygon turns exactly backwards (the opposite label would embed them).
  std::vector<int> mirrored_charts;
  [[nodiscard]] int total() const { return n_turning_points + n_zero_length_edges + n_unrealisable; }
};

/// Which defects beyond the thesis' turning points are counted.
struct DefectKinds {
  bool zero_length_edges = true;
  /// Off by default: it needs the plane-order search on every evaluation (tens of
  /// milliseconds on a 20K-triangle labelling), paid only by the search that needs it.
  bool unrealisable_faces = false;
  /// Node budget of that search here (an undecided labelling counts as unrealisable). The
  /// shared models' labellings are decided within 6K nodes; an undecided one spends the whole
  /// budget on every branch evaluation, so it is kept small.
  long realisability_node_budget = 20'000;
};

/// The defects of every boundary of `analysis`, in order, of the kinds asked for (the
/// unrealisable faces only on a valid analysis: the plane order needs valid corners).
LabelingDefects find_labeling_defects(const TriMesh& mesh, const ChartAnalysis& analysis,
                                      const TurningPointOptions& options = {}, const DefectKinds& kinds = {});

}  // namespace polyskel::polycut
