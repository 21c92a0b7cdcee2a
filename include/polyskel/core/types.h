// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Plain data types shared by every module. Matrices follow libigl's conventions
/// (V: #V x 3 positions, F: #F x 3 vertex indices, T: #T x 4, H: #H x 8) so data
/// moves to and from libigl, cinolib or CGAL adapters without conversion.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace polyskel {

using Vec3 = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;

/// Indexed triangle mesh. F may be empty (a point set, e.g. a `.xyz` or face-less `.ply`).
struct TriMesh {
  Eigen::MatrixX3d V;  ///< #V x 3 vertex positions
  Eigen::MatrixX3i F;  ///< #F x 3 vertex indices into rows of V, counter-clockwise seen from outside

  [[nodiscard]] int n_vertices() const { return static_cast<int>(V.rows()); }
  [[nodiscard]] int n_faces() const { return static_cast<int>(F.rows()); }
  [[nodiscard]] Vec3 vertex(int v) const { return V.row(v).transpose(); }
};

/// Tetrahedral mesh: T rows are 4 vertex indices, positively oriented.
struct TetMesh {
  Eigen::MatrixX3d V;
  Eigen::Matrix<int, Eigen::Dynamic, 4> T;
};

/// Hexahedral mesh: H rows are 8 vertex indices in VTK/MEDIT order
/// (bottom face 0-1-2-3 counter-clockwise seen from above, top face 4-5-6-7 above it).
struct HexMesh {
  Eigen::MatrixX3d V;
  Eigen::Matrix<int, Eigen::Dynamic, 8> H;
};

/// Axis-aligned bounding box.
struct BoundingBox {
  Vec3 min = Vec3::Constant(0.0);
  Vec3 max = Vec3::Constant(0.0);
  [[nodiscard]] Vec3 extent() const { return max - min; }
  [[nodiscard]] double diagonal() const { return (max - min).norm(); }
  [[nodiscard]] Vec3 center() const { return 0.5 * (min + max); }
};

}  // namespace polyskel
