// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Untangling of a tet mesh by moving its free (interior) vertices only: the fixed vertices (the
/// exact PolyCube surface) keep their positions. Per-vertex descent on the untangling-and-smoothing
/// functional of J.M. Escobar, E. Rodriguez, R. Montenegro, G. Montero, J.M. Gonzalez-Yuste,
/// "Simultaneous untangling and smoothing of tetrahedral meshes", CMAME 192, 2003: each tet
/// contributes (sum of squared edge lengths) / h(sigma)^(2/3), h(sigma) = (sigma + sqrt(sigma^2 +
/// 4 delta^2)) / 2 with sigma six times the signed volume; delta > 0 only near inverted tets.

#include <Eigen/Core>

namespace polyskel::polycut::detail {

struct UntangleStats {
  int n_inverted_before = 0;
  int n_inverted_after = 0;
  int n_sweeps = 0;
};

/// Moves vertices >= n_fixed of V, near inverted tets (growing rings), until no tet of T that has
/// a free vertex has signed volume <= 0, `max_sweeps` sweeps are done, or `patience` sweeps in a
/// row did not lower the number of inverted tets (a stall: typically tets resting on a flipped
/// surface triangle, which no interior move can fix). Deterministic (serial, fixed order).
UntangleStats untangle_free_vertices(const Eigen::Matrix<int, Eigen::Dynamic, 4>& T, int n_fixed,
                                     Eigen::MatrixX3d& V, int max_sweeps, int patience = 12);

}  // namespace polyskel::polycut::detail
