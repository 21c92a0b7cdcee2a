// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Discrete Gaussian curvature per vertex: the angle defect over the mixed Voronoi area.
///
/// References:
/// - M. Livesu, PhD thesis, Appendix A.3, Eq. A.4 (per-vertex area used for the ROI size).
/// - M. Meyer, M. Desbrun, P. Schroeder, A. H. Barr. "Discrete Differential-Geometry
///   Operators for Triangulated 2-Manifolds". VisMath 2002 / Springer 2003 ([MDSB03] in the
///   thesis): angle defect (their Eq. 9) and the mixed area (their Fig. 4).
///
/// Note on Eq. A.4: the thesis prints the Voronoi area as 1/8 sum (cot a + cot b) |v_i - v_j|;
/// the edge length must be squared for it to be an area (MDSB03 Eq. 7). We use the squared
/// length and, as the thesis suggests, the mixed area for obtuse triangles.

#include <Eigen/Core>

#include "polyskel/core/types.h"

namespace polyskel::registration {

struct GaussianCurvature {
  Eigen::VectorXd curvature;     ///< kappa_G(v) = angle_defect(v) / area(v), 1/length^2 (0 if area is 0)
  Eigen::VectorXd angle_defect;  ///< 2 pi - sum of corner angles (pi - sum on a border vertex), radians
  Eigen::VectorXd area;          ///< mixed Voronoi area of the vertex (MDSB03), length^2
};

/// Per-vertex discrete Gaussian curvature of a triangle mesh. Parallel, deterministic.
/// Vertices used by no face get zero curvature and zero area. A border vertex (on an edge with
/// one face) uses pi instead of 2 pi in its angle defect (its geodesic curvature).
/// @pre mesh.F indices are in [0, #V). @throws InvalidInputError otherwise.
GaussianCurvature compute_gaussian_curvature(const TriMesh& mesh);

}  // namespace polyskel::registration
