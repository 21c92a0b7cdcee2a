// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// k-th nearest-neighbour distances of a point set through a hash grid: the density probe
/// shared by point splatting (global spacing) and the skeleton's per-point spacing.

#include <vector>

#include <Eigen/Core>

namespace polyskel::geometry {

/// For each point index in `queries`, the distance to its k-th nearest other point of
/// `points` (coincident points skipped: they say nothing about density), searched among the
/// points of the (2 rings + 1)^3 grid cells of size `cell` around it; -1 where fewer than k
/// points lie there. Deterministic, parallel over the queries.
std::vector<double> kth_neighbour_distances(const Eigen::MatrixX3d& points, const std::vector<Eigen::Index>& queries,
                                            int k, double cell, int rings);

}  // namespace polyskel::geometry
