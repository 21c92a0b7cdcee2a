// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Closest point on a triangle soup: an axis-aligned bounding-box tree (median split) and the
/// exact point-triangle distance of C. Ericson, "Real-Time Collision Detection", 2005, §5.1.5.
/// Private to src/polycut (Hausdorff distance of the hex boundary to the input, projection of the
/// sliding hex boundary vertices).

#include <vector>

#include <Eigen/Core>

#include "polyskel/core/types.h"

namespace polyskel::polycut::detail {

/// Closest point of triangle (a, b, c) to p.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class TriangleBvh {
 public:
  TriangleBvh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
  /// Distance from p to the nearest triangle (exact, branch and bound).
  [[nodiscard]] double distance(const Vec3& p) const;

  struct ClosestPoint {
    Vec3 point = Vec3::Zero();
    int face = -1;  ///< row of F; -1 when the soup is empty
    double distance = 0.0;
  };
  /// The nearest point of the soup to p (ties: the first triangle met).
  [[nodiscard]] ClosestPoint closest(const Vec3& p) const;

 private:
  struct Node {
    Vec3 lo, hi;
    int first = 0, count = 0;  // leaf: triangles order_[first, first + count)
    int left = -1, right = -1;
  };
  int build(int first, int count);
  Eigen::MatrixX3d V_;
  Eigen::MatrixX3i F_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace polyskel::polycut::detail
