// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Tetrahedral mesh of the interior of a closed surface, with the surface kept exactly.
///
/// References:
///  - Thesis (Livesu), §2.4.3: "to avoid self-intersections and better preserve the input
///    structure, a volumetric mesh of the input model is used for the deformation".
///  - H. Si, "TetGen, a Delaunay-based quality tetrahedral mesh generator", ACM TOMS 41(2), 2015.
///    TetGen 1.5 as packaged by Debian (libtet1.5-dev), switches -p -Y -q -a -z -Q.
///
/// Deviations: the thesis does not name the mesher or its quality bounds. Edges between two surface
/// vertices through the interior are split (TetMeshingOptions::split_surface_chords). The surface
/// is checked for self-intersections first: Debian's TetGen 1.5.0 crashes (double free) instead
/// of throwing when it aborts on one.

#include "polyskel/core/types.h"

namespace polyskel::polycut {

struct TetMeshingOptions {
  /// TetGen -q: bound on the circumradius / shortest-edge ratio of the tets (TetGen's default 2.0).
  double max_radius_edge_ratio = 1.5;
  /// TetGen -a: volume bound, as a multiple of the volume of the regular tet whose edge is the
  /// surface's mean edge length (1 = tets about as large as the surface triangles). 8 (interior
  /// edges about twice the surface's): measured on spot, 93K -> 22K tets, whole pipeline 10.7 ->
  /// 3.0 s CPU, hex SJ min/mean -0.22/0.84 -> -0.19/0.81; on the 22K bunny 1.0 gives 685K tets and
  /// a CHOLMOD factor of several GB.
  double max_volume_rel = 8.0;
  /// false: only -p -Y (no Steiner points in the interior: fewest tets, poorest shapes).
  bool quality = true;
  /// Split every interior edge joining two surface vertices at its midpoint (repeatedly), so that
  /// each tet keeps an interior vertex: otherwise tets lying on one chart become flat when §2.5
  /// makes the chart planar. Not in the thesis, which does not discuss its tet mesh.
  bool split_surface_chords = true;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct TetMeshingResult {
  /// Tets positively oriented (det[b-a, c-a, d-a] > 0). Vertices 0..n_surface_vertices-1 are
  /// the input surface vertices, same order and bitwise the same coordinates; the rest are interior.
  TetMesh tets;
  int n_surface_vertices = 0;
  /// #F x 2: for input triangle f, the tet that has it as a face and the local index (0..3) of
  /// that tet's vertex opposite to it.
  Eigen::MatrixX2i surface_face_tet;
};

/// Tetrahedralises the volume bounded by `surface`, preserving its triangles exactly.
/// @pre surface closed, manifold, oriented outwards, not self-intersecting.
/// @throws InvalidInputError on an empty mesh or bad options; TopologyError when TetGen detects
///   a self-intersection; SolverError on any other TetGen failure or when the output's boundary
///   is not exactly the input.
TetMeshingResult tetrahedralize_interior(const TriMesh& surface, const TetMeshingOptions& options = {});

/// Signed volume of tet t (positive for a positively oriented tet).
double tet_signed_volume(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 4>& T, int t);

/// Number of tets whose signed volume is <= 0 (inverted or flat).
int count_inverted_tets(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 4>& T);

}  // namespace polyskel::polycut
