// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Foldover-free simplicial maps: untangling and distortion reduction of a piecewise-linear map
/// from reference simplices (the input's triangles or tets) to target positions, some coordinates
/// fixed. The energy of each simplex, with J the Jacobian of the map and d the dimension, is
///   (1 - theta) tr(J^T J) / chi(det J, eps)^(2/d) + theta (det J^2 + 1) / chi(det J, eps),
///   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2,
/// weighted by the reference size, minimised by L-BFGS while eps decreases to (almost) zero as
/// the map untangles: V. Garanzha, I. Kaporin, L. Kudryavtseva, F. Protais, N. Ray, D. Sokolov,
/// "Foldover-free maps in 50 lines of code", ACM TOG 40(4), 2021. The first term is the conformal
/// (shape) distortion, the second the area/volume distortion; with eps -> 0 both are barriers
/// against inverted simplices, so a map that untangles stays untangled.
///
/// Private to src/polycut. Deterministic: the energy and gradient are computed per simplex in
/// parallel into per-simplex slots and summed serially in a fixed order.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "polyskel/polycut/map_distortion.h"

namespace polyskel::polycut::detail {

/// One simplex of a D-dimensional map: D + 1 vertices (rows of the position matrix) and, per
/// target dimension, the coordinate (0..2) of the positions it uses. Positive orientation =
/// positive determinant of [x1 - x0, ..., xD - x0] in those coordinates.
template <int D>
struct MapSimplex {
  std::array<int, D + 1> vertices{};
  std::array<int, D> axes{};
  Eigen::Matrix<double, D, D> reference_inverse;  ///< inverse of the reference edge matrix
  double weight = 1.0;                            ///< reference area / volume
};

struct FoldoverFreeStats {
  int n_inverted_before = 0;
  int n_inverted_after = 0;
  int n_outer_iterations = 0;
  int n_evaluations = 0;
  double energy_before = 0.0;  ///< at eps ~ 0 (infinite when inverted)
  double energy_after = 0.0;
};

/// Columns: the edges b - a and c - a of triangle (a, b, c) in an orthonormal frame of its plane
/// (positive determinant = twice its area).
Eigen::Matrix2d triangle_in_its_plane(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Builds a simplex from its reference positions (rows of `reference`, `axes` of them for D = 2
/// in-plane coordinates, or a local frame: `reference_edges` columns are the reference edge
/// vectors in any orthonormal frame). Returns false when the reference is degenerate.
template <int D>
bool set_reference(MapSimplex<D>& simplex, const Eigen::Matrix<double, D, D>& reference_edges);

/// Minimises the energy over the entries of X (n x 3) whose `free_mask` entry is nonzero (same
/// shape as X); the others keep their value. X is updated in place.
template <int D>
FoldoverFreeStats optimise_foldover_free(const std::vector<MapSimplex<D>>& simplices,
                                         const Eigen::Matrix<char, Eigen::Dynamic, 3>& free_mask, Eigen::MatrixX3d& X,
                                         const MapEnergyOptions& options);

/// A quadratic pull of vertex `vertex` towards `anchor`: stiffness * |x - anchor|^2 is added to
/// the energy (keeps sliding vertices near where they started unless the simplices need them).
struct Tether {
  int vertex = -1;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  double stiffness = 0.0;
};

/// As optimise_foldover_free (3D), with the unknowns of vertex v in the orthonormal frame
/// frames[v] (rows = directions): local_free_mask(v, j) lets X.row(v) move along frames[v].row(j),
/// the other directions keep their value (a vertex sliding in a tangent plane or along a line);
/// plus the tethers' terms.
FoldoverFreeStats optimise_foldover_free_in_frames(const std::vector<MapSimplex<3>>& simplices,
                                                   const std::vector<Eigen::Matrix3d>& frames,
                                                   const Eigen::Matrix<char, Eigen::Dynamic, 3>& local_free_mask,
                                                   const std::vector<Tether>& tethers, Eigen::MatrixX3d& X,
                                                   const MapEnergyOptions& options);

}  // namespace polyskel::polycut::detail
