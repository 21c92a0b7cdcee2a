// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Positioning (thesis §2.5): the exact PolyCube. The deformation of §2.4.3 runs as-is, then with
/// soft planarity (each chart edge's end points pulled to the same coordinate along the chart's
/// axis), then once with hard planarity: every chart vertex gets its plane's coordinate exactly,
/// the plane coordinates being unknowns of the same least-squares solve (Eq. 2.4).
///
/// References:
///  - Thesis (Livesu), §2.5 "Positioning and parameterization", with §2.4.3 Eq. 2.4.
///  - M. Livesu et al., "PolyCut", ACM TOG 32(6), 2013.
///
/// Choices the thesis leaves open: a fixed number of soft iterations at a fixed planarity weight;
/// charts of one axis that share a vertex share one plane (a valid labelling has none); the hard
/// solve reuses the rotations of the last soft iteration. Eq. 2.4 does not prevent inverted tets;
/// those left are untangled by moving interior vertices (detail/tet_untangling.h, after Escobar
/// et al. 2003), never the surface.

#include <vector>

#include "polyskel/polycut/polycube_deformation.h"

namespace polyskel::polycut {

struct PolycubePositioningOptions {
  PolycubeDeformationOptions deformation;  ///< §2.5: "the iterative normal rotation process is applied as-is"
  /// Rotation + soft-planarity solves (§2.5 "gradual deformation with soft constraints").
  int n_soft_iterations = 6;
  /// Weight of the planarity term per chart edge, relative to Eq. 2.4's unit edge weight.
  double soft_planarity_weight = 10.0;
  /// Rotation + hard-planarity solves (§2.5, "the final solution").
  int n_hard_iterations = 1;
  /// Sweeps of interior-vertex untangling when the hard solve leaves inverted tets (0 = none),
  /// done only when no surface triangle is flipped (else the surface map re-solves the interior),
  /// and stopped after 12 sweeps without progress. Not in the thesis; the surface does not move.
  int max_untangle_sweeps = 200;
  /// After the hard solve, the planes at the two ends of every PolyCube edge are put in the order
  /// that keeps each adjacent face on its chart's side (read on the soft-planar solution), at
  /// least a quarter of the edge's length apart, moving them as little as possible. Not in the
  /// thesis: without it small faces come out mirrored (bunny: 12 charts folded).
  bool enforce_plane_order = true;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

/// One PolyCube face plane: `axis` coordinate == `coordinate` for all its charts.
struct PolycubePlane {
  int axis = 0;
  double coordinate = 0.0;
};

struct PolycubePositioningResult {
  Eigen::MatrixX3d V;                  ///< positioned tet vertices; surface vertices first
  Eigen::VectorXi chart_of_face;       ///< chart of each surface triangle
  std::vector<int> chart_label;        ///< label of each chart
  std::vector<int> plane_of_chart;     ///< plane of each chart
  std::vector<PolycubePlane> planes;
  double planarity_residual = 0.0;     ///< max |coordinate - plane| over chart vertices (0 by construction)
  int n_inverted_tets = 0;             ///< signed volume <= 0 in the positioned mesh
  int n_plane_orders_violated = 0;     ///< PolyCube edges whose end planes the hard solve misordered
  /// Faces whose turning number the orientation read on the soft solution got wrong (see
  /// polycube_edge_orientation.h), those left after its repair, corners left with two reflex
  /// angles, and plane pairs whose order the repair reversed.
  int n_faces_misturned = 0;
  int n_faces_misturned_after = 0;
  int n_corners_misturned_after = 0;
  int n_plane_pairs_reoriented = 0;
  /// No orientation of the PolyCube edges embeds every face: no PolyCube realises the labelling
  /// (PolycubeEdgeOrientation::proven_unrealisable), the map must keep flips.
  bool labeling_unrealisable = false;
  int n_inverted_tets_before_untangling = 0;  ///< the same right after the hard solve
  int n_flipped_faces = 0;             ///< surface triangles whose normal is not their label direction
  double normal_deviation_input_deg = 0.0;     ///< area-weighted mean angle normal vs label, input
  double normal_deviation_deformed_deg = 0.0;  ///< after the as-is deformation
  double normal_deviation_soft_deg = 0.0;      ///< after soft planarity
};

/// Computes the PolyCube geometry of `surface` under `labeling` (see polycube_deformation.h for
/// the parameters and exceptions).
PolycubePositioningResult position_polycube(const TriMesh& surface, const TetMeshingResult& volume,
                                            const Labeling& labeling,
                                            const PolycubePositioningOptions& options = {},
                                            const ProgressCallback& progress = {});

}  // namespace polyskel::polycut
