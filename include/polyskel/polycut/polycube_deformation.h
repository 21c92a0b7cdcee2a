// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Tentative PolyCube deformation (thesis §2.4.3, Eq. 2.4): the volume is deformed so that each
/// surface triangle's normal turns towards its label direction, edges keeping their length.
///
/// References:
///  - Thesis (Livesu), §2.4.3 "PolyCube deformation", Eq. 2.4.
///  - M. Livesu, N. Vining, A. Sheffer, J. Gregson, R. Scateni, "PolyCut: monotone graph-cuts for
///    PolyCube base-complex construction", ACM TOG 32(6), 2013.
///  - J. Gregson, A. Sheffer, E. Zhang, "All-hex mesh generation via volumetric PolyCube
///    deformation", CGF 30(5), 2011 [GSZ11] (the deformation this one is based on).
///
/// Deviations / choices the thesis leaves open: the propagation of the rotations from the
/// chart-interior vertices to the rest is a harmonic interpolation of the rotation matrices over
/// the tet graph (unit edge weights), projected back onto SO(3) with an SVD; Eq. 2.4 uses unit edge
/// weights; one vertex is pinned to remove the translation (Eq. 2.4 is translation invariant).

#include "polyskel/core/progress.h"
#include "polyskel/core/types.h"
#include "polyskel/polycut/labeling.h"
#include "polyskel/polycut/tet_meshing.h"

namespace polyskel::polycut {

struct PolycubeDeformationOptions {
  /// Rotation + Eq. 2.4 solves; §2.4.3: "the process is repeated two more times" (3 in total).
  int n_iterations = 3;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct PolycubeDeformationResult {
  Eigen::MatrixX3d V;  ///< deformed positions of the tet vertices (the tets' connectivity is unchanged)
  double normal_deviation_before_deg = 0.0;  ///< area-weighted mean angle normal vs label, input
  double normal_deviation_after_deg = 0.0;   ///< the same on the deformed surface
  int n_inverted_tets = 0;                   ///< tets with signed volume <= 0 after the deformation
};

/// Deforms the tet mesh of `surface` towards the PolyCube its labelling describes.
/// @param surface the closed surface; its vertices are the first vertices of `volume.tets`.
/// @param volume  from tetrahedralize_interior(surface).
/// @param labeling one label per triangle of `surface` (labeling.h), a polycube labelling.
/// @throws InvalidInputError on mismatched sizes, labels outside [0,6), opposite labels on one
///   vertex, or no chart-interior vertex; SolverError when a factorisation fails.
PolycubeDeformationResult deform_towards_polycube(const TriMesh& surface, const TetMeshingResult& volume,
                                                  const Labeling& labeling,
                                                  const PolycubeDeformationOptions& options = {},
                                                  const ProgressCallback& progress = {});

}  // namespace polyskel::polycut
