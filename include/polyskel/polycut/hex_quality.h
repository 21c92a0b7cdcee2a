// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Quality of a hex mesh: the scaled Jacobian per hex and the Hausdorff distance between the
/// hex boundary and a reference surface (issue 3 metrics, thesis Fig. 2.15).
///
/// Scaled Jacobian of a hex: the minimum over its 8 corners of det[e1, e2, e3] / (|e1||e2||e3|),
/// e1..e3 the three edges leaving the corner in right-handed order (1 for a cube, <= 0 when
/// inverted). P.M. Knupp, "Achieving finite element mesh quality via optimization of the Jacobian
/// matrix norm and associated quantities", IJNME 48, 2000 (the corner Jacobians).
///
/// Hausdorff distance: max of the two one-sided distances, each the max over samples (vertices,
/// edge midpoints and face centroids) of the exact distance to the other surface's triangles
/// (hex quads split along a diagonal). A sample-based lower bound of the true Hausdorff distance.

#include "polyskel/core/types.h"

namespace polyskel::polycut {

/// Scaled Jacobian of each hex (VTK/MEDIT corner order).
Eigen::VectorXd hex_scaled_jacobians(const HexMesh& mesh);
/// Scaled Jacobian of hex h of (V, H).
double hex_scaled_jacobian(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 8>& H, Eigen::Index h);

struct ScaledJacobianStats {
  double min = 0.0;
  double mean = 0.0;
  double p01 = 0.0;   ///< 1st percentile
  int n_inverted = 0; ///< scaled Jacobian <= 0
};
ScaledJacobianStats scaled_jacobian_stats(const Eigen::VectorXd& sj);

struct HausdorffDistance {
  double surface_to_boundary = 0.0;  ///< max over samples of the input of the distance to the hex boundary
  double boundary_to_surface = 0.0;  ///< max over samples of the hex boundary of the distance to the input
  double mean_boundary_to_surface = 0.0;
  double boundary_vertices_to_surface = 0.0;  ///< max over the hex boundary vertices only
  [[nodiscard]] double symmetric() const { return surface_to_boundary > boundary_to_surface ? surface_to_boundary : boundary_to_surface; }
};

/// Distances between `surface` and the quads `boundary` on vertices `V` (absolute units).
HausdorffDistance hausdorff_distance(const TriMesh& surface, const Eigen::MatrixX3d& V,
                                     const Eigen::Matrix<int, Eigen::Dynamic, 4>& boundary);

}  // namespace polyskel::polycut
