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

#include <cstddef>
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
  /// When no move keeps the chart count, accept one that creates a single chart (the
  /// PolyCube face of the boundary's axis that the turn needs), provided the result has no
  /// more charts of fewer than `min_new_chart_faces` faces than before (no new sliver).
  bool allow_new_chart = true;
  size_t min_new_chart_faces = 12;
  /// Count zero-length PolyCube edges as defects, next to the turning points, and move them
  /// away (labeling_defects.h).
  bool remove_zero_length_edges = true;
};

struct BoundaryStraighteningResult {
  int moves_tried = 0;
  int moves_kept = 0;
  int charts_created = 0;  ///< moves kept that created a chart (allow_new_chart)
  int defects_before = 0;  ///< turning points plus zero-length edges (labeling_defects.h)
  int defects_after = 0;
};

/// Straightens the non-monotone boundaries of `labels` in place, and removes its zero-length
/// PolyCube edges with the same moves (labeling_defects.h): a move is kept when the defects
/// (turning points plus zero-length edges) decrease. Faces whose `allowed`
/// mask (may be empty: no constraint) excludes either label of a boundary never change.
/// Deterministic: boundaries and moves are visited in a fixed order.
BoundaryStraighteningResult straighten_turning_points(const TriMesh& mesh,
                                                      const geometry::MeshAdjacency& adjacency,
                                                      const PolycubeEnergy& problem, Labeling& labels,
                                                      const std::vector<std::uint8_t>& allowed,
                                                      const TurningPointOptions& turning_points = {},
                                                      const BoundaryStraighteningOptions& options = {});

/// Beyond the thesis: the search can leave valid charts of a handful of triangles (a face of
/// the PolyCube a few triangles wide, which the positioning cannot order and the hex mesh
/// cannot resolve). A chart is small when it has fewer than `max_faces` faces AND covers
/// less than `max_area_fraction` of the surface (so the few large triangles of a coarse CAD
/// face never count as small) AND its faces do not face its label (a small step of a CAD
/// part, within `max_feature_angle_deg` and bounded by creases, is shape, not noise).
struct SmallChartOptions {
  size_t max_faces = 12;            ///< 0: keep every chart
  double max_area_fraction = 1e-3;
  /// A small chart whose faces are on average this close (degrees) to its label's direction
  /// is a real face of the shape (a step of a CAD part) and is kept.
  double max_feature_angle_deg = 20.0;
  /// ... and only if its boundary is a crease: the length-weighted mean angle between the
  /// normals across its boundary edges is at least this (a CAD step's edges are sharp; a
  /// bump of an organic surface that happens to face an axis is not).
  double min_feature_crease_deg = 30.0;
  /// Rings around the chart (mean edge lengths) re-cut, in order, and the factors on c there;
  /// a strong compactness would let a bumpy region fragment once the fidelity is weakened.
  std::vector<double> radii_in_edges = {2.0, 4.0, 8.0};
  std::vector<double> compactness_factors = {1.0, 2.0};
};

/// Dissolves small charts into their neighbours (a re-cut of the chart and a ring around it
/// among the neighbours' labels), each removal kept only if the labelling stays valid with
/// no more turning points, fewer charts and fewer small ones. Returns how many charts fewer
/// the labelling has. Deterministic.
int remove_small_charts(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
                        Labeling& labels, const SmallChartOptions& options = {},
                        const TurningPointOptions& turning_points = {});

/// Beyond the thesis: moves every boundary back towards the optimum of the plain energy of
/// Eq. 2.1 (a two-label re-cut of its charts within `radius_in_edges` mean edge lengths),
/// keeping a move only if the chart structure, the validity and the turning points stay.
/// Returns the boundaries moved. Deterministic.
int polish_boundaries(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
                      Labeling& labels, double radius_in_edges = 4.0, const TurningPointOptions& turning_points = {});

}  // namespace polyskel::polycut
