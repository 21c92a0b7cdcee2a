// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Joint max-min optimisation of the scaled Jacobian over a patch of hex vertices: the patch's
/// vertices move together (each along its own allowed directions) to raise the smallest corner
/// scaled Jacobian of the hexes they belong to. The minimum is not differentiable, so its smooth
/// lower bound, the soft minimum
///   m_beta(s) = -(1 / beta) log sum_i exp(-beta s_i)     (<= min_i s_i, within log(n) / beta),
/// is maximised by L-BFGS for increasing sharpness beta (the "Kreisselmeier-Steinhauser" function
/// of max-min design: G. Kreisselmeier, R. Steinhauser, "Systematic control design by optimizing
/// a vector performance index", IFAC 1979). One vertex at a time (the greedy search of
/// hex_smoothing.cpp) stalls where two corners of neighbouring vertices bound each other: moving
/// either alone lowers the other (bunny ear: 0.243, while the patch reaches 0.45 in its tangent
/// planes). Private to src/polycut; deterministic (serial, fixed order).

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "polyskel/core/types.h"

namespace polyskel::polycut::detail {

/// A vertex of the patch: it moves to place(start + length * sum_k x_k directions.row(k)),
/// |x_k| < reach.
struct PatchVertex {
  int vertex = -1;
  Eigen::Matrix<double, Eigen::Dynamic, 3> directions;  ///< 1-3 orthonormal rows
  double length = 1.0;                                  ///< the vertex's length scale (mean hex edge)
  /// Each coordinate stays within this many lengths of the start (a log barrier): the moves are
  /// local.
  double reach = 0.5;
  /// Where a point goes (a boundary vertex: onto the input, in its tangent plane to first order,
  /// so the gradient along `directions` stays right); empty: the point itself.
  std::function<Vec3(const Vec3&)> place;
};

struct SoftMinOptions {
  /// Sharpness of the soft minimum per stage (scaled Jacobian is dimensionless, so beta is too):
  /// each stage starts where the previous ended; at 200 the soft minimum of ~1000 corners is
  /// within log(1000) / 200 = 0.035 of the true one and the weights sit on the few worst.
  std::vector<double> sharpness{20.0, 50.0, 100.0, 200.0};
  int max_iterations = 200;  ///< L-BFGS iterations per stage
};

/// Moves the patch vertices of `V` (in place) to raise the soft minimum of the corner scaled
/// Jacobians of `hexes` (the hexes of H to measure: every hex that has a patch vertex). Returns
/// the smallest corner scaled Jacobian of those hexes afterwards (V is left at the best point
/// found, which may be the start).
double maximise_soft_min_scaled_jacobian(Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 8>& H,
                                         const std::vector<int>& hexes, const std::vector<PatchVertex>& patch,
                                         const SoftMinOptions& options = {});

/// Smallest corner scaled Jacobian of the listed hexes of (V, H).
double smallest_scaled_jacobian(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 8>& H,
                                const std::vector<int>& hexes);

}  // namespace polyskel::polycut::detail
