// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The initial map from the input surface onto the exact PolyCube (thesis §2.5): each chart
/// boundary is mapped onto its PolyCube edge by arc length, each chart interior into its planar
/// face with mean-value weights (a Tutte embedding with positive weights); then the interior of
/// the volume is re-solved with the surface fixed (Eq. 2.4 with Dirichlet boundary) and untangled.
///
/// References:
///  - Thesis (Livesu), §2.5 "Positioning and parameterization".
///  - M.S. Floater, "Mean value coordinates", CAGD 20(1), 2003 (the weights).
///  - W.T. Tutte, "How to draw a graph", 1963 (bijectivity for convex faces).
///
/// Deviations: the thesis embeds chart interiors with [XCGL11] (robust for concave faces); here
/// the mean-value weights are taken on the positioned surface when the chart is not folded there
/// (they then reproduce that embedding, so a concave face that was already embedded stays so)
/// and on the input otherwise. Not yet done: the distortion-reducing map improvement of §2.5.

#include "polyskel/polycut/map_distortion.h"
#include "polyskel/polycut/polycube_positioning.h"

namespace polyskel::polycut {

struct SurfaceMapOptions {
  /// §2.5 map improvement: after the initial embedding, the surface map and then the volume map
  /// minimise a foldover-free distortion energy (untangling what the embedding folded).
  bool improve_map = true;
  /// Chart-boundary vertices slide along their PolyCube edge during the improvement (§2.5:
  /// "vertices ... are allowed to slide"); corners stay.
  bool slide_on_edges = true;
  /// Surface: shape and area terms balanced, as for the volume. The hex grid is uniform on the
  /// PolyCube, so the quads a part of the input gets follow the map's area: with the shape term
  /// dominant (theta 0.1) curved tips and thin parts shrink on the PolyCube, are covered by few
  /// large quads and their chords leave the input (spot's horns: Hausdorff 1.53% -> 0.96%,
  /// rocker arm 1.09% -> 0.61%; measured in docs/polycut_volume.md, session 8). Table 2.1 weighs
  /// angle and area distortion alike.
  MapEnergyOptions surface_energy{.theta = 0.5};
  /// First, the folds of the initial embedding are untangled alone (the rest stays), with
  /// more patience: bimba (c = 4) needs 136 eps updates, with long stretches where the number of
  /// flips does not fall while the smallest determinant still grows. Ours.
  MapEnergyOptions surface_untangling{.theta = 0.1, .max_outer_iterations = 300, .stall_iterations = 60};
  /// Rings of triangles around the flipped ones that the first untangling pass may move.
  int untangling_rings = 4;
  /// Volume: shape and volume terms balanced.
  MapEnergyOptions volume_energy{.theta = 0.5, .max_lbfgs_iterations = 100, .local_untangling_rings = 4};
  /// Untangling sweeps for the volume after the surface moved (see PolycubePositioningOptions);
  /// only used for tets still inverted after the improvement.
  int max_untangle_sweeps = 200;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct SurfaceMapResult {
  Eigen::MatrixX3d V;            ///< all tet vertices; the first #surface rows are the PolyCube surface
  int n_flipped_faces = 0;       ///< surface triangles not facing their label direction (or flat)
  int n_flipped_faces_initial = 0;  ///< the same after the initial embedding, before the improvement
  int n_inverted_tets = 0;       ///< after untangling
  int n_inverted_tets_before_untangling = 0;
  int n_polycube_edges = 0;      ///< chart boundary chains mapped by arc length
  int n_degenerate_polycube_edges = 0;  ///< chains whose corners coincide (zero length)
  double planarity_residual = 0.0;      ///< max distance of a chart vertex to its plane (0 by construction)
};

/// Splits at its midpoint every edge inside a chart whose two endpoints lie on chart boundaries
/// (a chord), until none is left; the new triangles keep their label, the geometry is unchanged.
/// Why: a chord's endpoints are placed on the PolyCube face's boundary, so when they are on one
/// PolyCube edge the triangles between the chord and that edge are flat whatever the embedding,
/// and elsewhere the chord is a straight segment that may leave a concave face. After the split
/// every triangle has a vertex free to move inside its face. Call before tet meshing.
/// Returns the number of edges split.
/// @throws InvalidInputError when the labelling has the wrong size or values.
int split_chart_chords(TriMesh& surface, Labeling& labeling);

/// Maps `surface` onto the PolyCube of `positioned` (position_polycube's result on the same inputs).
/// @throws InvalidInputError on mismatched inputs; SolverError when a solve fails.
SurfaceMapResult map_to_polycube(const TriMesh& surface, const TetMeshingResult& volume, const Labeling& labeling,
                                 const PolycubePositioningResult& positioned, const SurfaceMapOptions& options = {});

}  // namespace polyskel::polycut
