// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The curve-skeleton: an undirected graph embedded in 3D with the radius of a maximal ball at
/// every node (thesis §5.1.2, Eq. 5.5: "each voxel stores the radius of the maximal ball
/// centered in it"), plus the graph measures reported by the CLI and the Laplacian smoothing
/// of §5.1.4 that keeps leaves and joints in place.

#include <array>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::skeleton {

struct SkeletonGraph {
  Eigen::MatrixX3d nodes;                ///< #N x 3 node positions
  Eigen::VectorXd radius;                ///< #N maximal-ball radii (<= 0: unknown)
  std::vector<std::array<int, 2>> edges;  ///< undirected, 0-based node indices, no self-loops

  [[nodiscard]] int n_nodes() const { return static_cast<int>(nodes.rows()); }
  [[nodiscard]] int n_edges() const { return static_cast<int>(edges.size()); }
  [[nodiscard]] Vec3 node(int i) const { return nodes.row(i).transpose(); }
};

/// Graph measures. loops is the first Betti number E - V + C (independent cycles).
struct SkeletonStats {
  int nodes = 0;
  int edges = 0;
  int leaves = 0;      ///< degree-1 nodes
  int joints = 0;      ///< degree >= 3 nodes
  int loops = 0;       ///< E - V + C
  int components = 0;  ///< connected components (isolated nodes count)
  double length = 0.0; ///< total edge length
};

/// Checks sizes, finite coordinates, edge indices in range and no self-loops.
/// @throws InvalidInputError naming the first problem.
void validate(const SkeletonGraph& graph);

/// Node adjacency lists (neighbours in increasing index order; duplicate edges kept once).
std::vector<std::vector<int>> adjacency(const SkeletonGraph& graph);

/// Node degrees (duplicate edges counted once).
std::vector<int> degrees(const SkeletonGraph& graph);

/// Connected-component id per node (0-based, numbered in order of the lowest node index).
std::vector<int> component_ids(const SkeletonGraph& graph, int* n_components = nullptr);

SkeletonStats compute_stats(const SkeletonGraph& graph);

/// Concatenates graphs (indices of later graphs shifted).
SkeletonGraph merged(const std::vector<SkeletonGraph>& graphs);

/// Removes duplicate edges and self-loops; keeps node order.
SkeletonGraph canonical(const SkeletonGraph& graph);

/// Laplacian smoothing of §5.1.4: every degree-2 node moves towards the mean of its
/// neighbours, p <- (1 - weight) p + weight mean(neighbours), `iterations` times (Jacobi
/// updates, so the result does not depend on node order). Leaves and joints never move, which
/// keeps branches from shrinking. The thesis gives no iteration count.
struct SmoothingOptions {
  int iterations = 10;  ///< Jacobi sweeps
  double weight = 0.5;  ///< step towards the neighbours' mean, in (0, 1]
  void validate() const;  ///< @throws InvalidInputError
};
SkeletonGraph laplacian_smoothing(const SkeletonGraph& graph, const SmoothingOptions& options = {});

}  // namespace polyskel::skeleton
