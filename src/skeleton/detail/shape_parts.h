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

/// Connected parts of a mesh after welding coincident vertices (see naive_skeleton.h): parts
/// with less than 0.5% of the area are attached to the part whose bounding box holds them
/// (dropped otherwise), parts nested inside another part are merged into it, and a mesh whose
/// small parts hold more than 10% of the area (a soup) is returned whole.
std::vector<TriMesh> split_parts(const TriMesh& mesh);

}  // namespace polyskel::skeleton::detail
