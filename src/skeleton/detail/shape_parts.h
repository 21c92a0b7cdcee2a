// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the skeleton module: PCA frames and the split of a mesh into parts.

#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::skeleton::detail {

/// local = axes^T (world - origin); axes columns: middle, greatest, least principal axis.
struct Frame {
  Vec3 origin = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  [[nodiscard]] Vec3 to_local(const Vec3& p) const { return axes.transpose() * (p - origin); }
  [[nodiscard]] Vec3 to_world(const Vec3& q) const { return origin + axes * q; }
};

/// PCA frame (§5.1.2): area-weighted second moments of the triangles (vertices for point sets),
/// origin at the centre of the bounding box in that frame. Axis signs: largest |component|
/// positive, then made right-handed by the least axis.
Frame pca_frame(const TriMesh& shape);

/// Local sample spacing of a point set, per point: the distance to its k-th nearest neighbour
/// (duplicates skipped) divided by sqrt(k / pi), which is the step 1 / sqrt(density) of a
/// uniform sampling; `fallback` where fewer than k neighbours lie within the search cells.
std::vector<double> local_point_spacing(const Eigen::MatrixX3d& points, int k, double fallback);

/// What the naive method needs of a part's topology (geometry::TopologyReport's flags): whether
/// it is closed, edge-manifold and consistently oriented (its silhouettes may then be drawn from
/// one orientation of triangles), and its genus when it is also vertex-manifold (-1 otherwise).
struct PartTopology {
  bool closed_oriented = false;
  int genus = -1;
};

/// Same flags as geometry::compute_topology_report, without its adjacency, duplicate and area
/// passes: the half-edges are bucketed by their lower vertex (counting sort) and matched with
/// their twins; the fans around each vertex are the cycles of "twin of the previous half-edge".
/// Meshes that are not closed, edge-manifold and oriented, or have a face with a repeated
/// vertex, go to the full report.
PartTopology part_topology(const TriMesh& mesh);

/// Connected parts of a mesh after welding coincident vertices (see naive_skeleton.h): parts
/// with less than 0.5% of the area are attached to the part whose bounding box holds them
/// (dropped otherwise), parts nested inside another part are merged into it, and a mesh whose
/// small parts hold more than 10% of the area (a soup) is returned whole.
std::vector<TriMesh> split_parts(const TriMesh& mesh);

}  // namespace polyskel::skeleton::detail
