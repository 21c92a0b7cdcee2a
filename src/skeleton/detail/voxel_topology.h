// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the skeleton module: the voting grid of the naive method and the graph steps that
// turn it into a skeleton (thesis §5.1.3 ORG spanning tree, §5.1.4 topology recovery).

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "polyskel/core/timer.h"
#include "polyskel/core/types.h"
#include "polyskel/skeleton/skeleton_graph.h"

namespace polyskel::skeleton::detail {

/// Regular voxel grid (Eq. 5.4) with per-voxel votes, radius (Eq. 5.5), the sum of the voting
/// points (for sub-voxel node positions) and visual-hull membership.
struct VoxelGrid {
  int nx = 0, ny = 0, nz = 0;
  Vec3 origin = Vec3::Zero();  ///< corner of voxel (0, 0, 0)
  double h = 1.0;              ///< voxel side
  std::vector<std::uint32_t> votes;
  std::vector<std::uint16_t> views;  ///< distinct stereo pairs that voted the voxel
  std::vector<std::int32_t> last_view;
  std::vector<float> radius;   ///< +inf until voted
  std::vector<double> sum;     ///< 3 per voxel
  std::vector<std::uint8_t> hull;

  void allocate(int x, int y, int z) {
    nx = x;
    ny = y;
    nz = z;
    const std::size_t n = size();
    votes.assign(n, 0);
    views.assign(n, 0);
    last_view.assign(n, -1);
    radius.assign(n, std::numeric_limits<float>::infinity());
    sum.assign(3 * n, 0.0);
    hull.assign(n, 0);
  }
  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  }
  [[nodiscard]] std::int64_t index(int x, int y, int z) const {
    return (static_cast<std::int64_t>(z) * ny + y) * nx + x;
  }
  [[nodiscard]] Vec3 center(std::int64_t i) const {
    const std::int64_t x = i % nx, y = (i / nx) % ny, z = i / (static_cast<std::int64_t>(nx) * ny);
    return origin + h * Vec3(static_cast<double>(x) + 0.5, static_cast<double>(y) + 0.5, static_cast<double>(z) + 0.5);
  }
  /// Voxel containing p, or -1 outside the grid.
  [[nodiscard]] std::int64_t locate(const Vec3& p) const {
    const Vec3 q = (p - origin) / h;
    const double fx = std::floor(q.x()), fy = std::floor(q.y()), fz = std::floor(q.z());
    if (fx < 0 || fy < 0 || fz < 0 || fx >= nx || fy >= ny || fz >= nz) return -1;
    return index(static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz));
  }
};

struct TopologyCounts {
  int tree_nodes = 0;
  int pruned_branches = 0;
  int collapsed_branches = 0;
  int loops_closed = 0;
  int trimmed_tips = 0;
};

struct TopologyParams {
  double zone_scale = 1.0;
  int min_views = 2;
  bool loops = true;
  int max_loops = -1;  ///< known number of tunnels (closed manifold input); -1: the hull's b1
  int betti_closing = 1;  ///< voxels of closing before the hull's b1 is counted (see hull_first_betti)
  /// Perceptual core extraction: a terminal branch whose end point stands out of its joint's
  /// zone by less than this (model units) is pruned too (noisy input: the noise's reach).
  double prune_slack = 0.0;
  /// Loop recovery: when set, a closure is kept only if the loop it makes goes around a hole of
  /// some view that the loops kept so far do not account for: `loop_holes` returns, for a closed
  /// polyline (grid-frame positions), one bit per silhouette hole (set: the polyline's projection
  /// encloses the hole an odd number of times), and the bit vectors of the kept loops must be
  /// linearly independent over Z2. Unset: the §5.1.4 test and the max_loops cap alone.
  std::function<std::vector<std::uint64_t>(const std::vector<Vec3>&)> loop_holes;
  bool trim_tips = true;    ///< cut terminal branches back to where their zone reaches the end (trim_tips)
  bool hull_radii = false;  ///< radii = distance to the hull boundary (else Eq. 5.5's minimum)
};

/// ORG spanning forest of the hull voxels, weak-leaf pruning, perceptual core extraction,
/// branch collapsing and loop recovery. Appends "spanning_tree" and "topology" to `times`.
/// Returns the skeleton in grid coordinates (no smoothing).
SkeletonGraph voxel_skeleton(const VoxelGrid& grid, const TopologyParams& params, TopologyCounts& counts,
                             StageTimes& times);

/// First Betti number (independent tunnels) of the union of the hull voxels as closed cubes:
/// b1 = b0 + b2 - chi, chi from the cubical complex, b0 its 26-components, b2 the cavities.
/// Counted after a morphological closing of `closing` voxels (3x3x3 cube): tunnels narrower
/// than about two voxels are the grid's aliasing of the hull's boundary (the intersection of
/// 42 dilated extrusions), not tunnels of the shape, which the grid could not resolve anyway.
int hull_first_betti(const VoxelGrid& grid, int closing = 0);

/// Drops the 26-components of the hull with fewer voxels than min_fraction times the largest
/// (outliers of a point cloud, sampling gaps); returns how many were dropped.
int drop_small_components(VoxelGrid& grid, double min_fraction);

/// The voxels to keep of a mesh's visual hull: the `solid` ones (centre inside the mesh) plus the
/// `surface` ones (crossed by the mesh) that a thin part needs: every surface voxel farther than
/// one voxel from the solid (a part thinner than a voxel) with its shortest path back to the
/// solid, every surface component that no solid voxel touches, and, where the solid is split,
/// the shortest surface paths that reconnect it (multi-source BFS from the solid; where two
/// fronts of different solid components meet, both paths are kept). Each 26-component of
/// solid + surface thus stays one component. Deterministic (index order).
std::vector<std::uint8_t> keep_connected_surface(const VoxelGrid& grid, const std::vector<std::uint8_t>& solid,
                                                 const std::vector<std::uint8_t>& surface);

/// Squared Euclidean distance (in voxels) from every voxel centre to the nearest centre of a
/// `source` voxel; the grid's exterior counts as a source when `border_is_source`. Separable
/// exact EDT [Felzenszwalb-Huttenlocher], one 1D lower-envelope pass per axis.
std::vector<float> squared_distance_to(const VoxelGrid& grid, const std::vector<std::uint8_t>& source,
                                       bool border_is_source);

/// The solid bounded by a sampled closed surface, the analogue of a mesh's parity test for a
/// point cloud: `samples` marks the voxels that contain a sample. Voxels farther than `reach`
/// (voxels) from every sample voxel and 6-connected to the grid's border are the exterior
/// (gaps between samples narrower than 2 * reach do not let it through: a 26-connected shell
/// separates 6-connected space); the solid is every voxel farther than `reach` from the
/// exterior: a morphological closing of the samples by a ball of radius `reach`, with the
/// cavities it encloses. Sample voxels always belong to it. A gap wider than 2 * reach (a scan
/// hole) lets the exterior in and leaves only the closed shell: then `cavity`, the voxels beyond
/// the reach that the exterior did not get to, is 0.
struct SampledSolid {
  std::vector<std::uint8_t> solid;
  std::size_t cavity = 0;
};
SampledSolid sampled_solid(const VoxelGrid& grid, const std::vector<std::uint8_t>& samples, double reach);

/// Caps each node's radius (Eq. 5.5's minimum of silhouette thicknesses, which overlapping parts
/// inflate in every view that does not separate them) by the node's distance to the boundary of
/// the voxel set it lies in: a maximal ball cannot leave the (carved) visual hull.
void clamp_radii_to_hull(SkeletonGraph& graph, const VoxelGrid& grid);

/// Number of 26-connected components of the hull voxels.
int hull_components(const VoxelGrid& grid);

}  // namespace polyskel::skeleton::detail
