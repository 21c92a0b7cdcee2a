// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace polyskel::polycut::detail {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = va + vb + vc;
  if (!(std::abs(denominator) > 0.0)) return a;  // degenerate triangle
  return a + (vb / denominator) * ab + (vc / denominator) * ac;
}

TriangleBvh::TriangleBvh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) : V_(V), F_(F) {
  order_.resize(static_cast<size_t>(F_.rows()));
  for (int f = 0; f < F_.rows(); ++f) order_[static_cast<size_t>(f)] = f;
  nodes_.reserve(2 * order_.size() / 4 + 2);
  if (!order_.empty()) build(0, static_cast<int>(order_.size()));
}

int TriangleBvh::build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int k = first; k < first + count; ++k)
    for (int c = 0; c < 3; ++c) {
      const Vec3 x = V_.row(F_(order_[static_cast<size_t>(k)], c)).transpose();
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  nodes_[static_cast<size_t>(index)].lo = lo;
  nodes_[static_cast<size_t>(index)].hi = hi;
  if (count <= 4) {
    nodes_[static_cast<size_t>(index)].first = first;
    nodes_[static_cast<size_t>(index)].count = count;
    return index;
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  auto centroid = [&](int f) {
    return V_(F_(f, 0), axis) + V_(F_(f, 1), axis) + V_(F_(f, 2), axis);
  };
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int f, int g) { return centroid(f) < centroid(g); });
  const int left = build(first, half);
  const int right = build(first + half, count - half);
  nodes_[static_cast<size_t>(index)].left = left;
  nodes_[static_cast<size_t>(index)].right = right;
  return index;
}

double TriangleBvh::distance(const Vec3& p) const {
  if (nodes_.empty()) return std::numeric_limits<double>::infinity();
  return closest(p).distance;
}

TriangleBvh::ClosestPoint TriangleBvh::closest(const Vec3& p) const {
  ClosestPoint result;
  result.distance = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return result;
  auto box_distance2 = [&](const Node& n) {
    const Vec3 d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0);
    return d.squaredNorm();
  };
  double best2 = std::numeric_limits<double>::infinity();
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[static_cast<size_t>(stack.back())];
    stack.pop_back();
    if (box_distance2(node) >= best2) continue;
    if (node.left < 0) {
      for (int k = node.first; k < node.first + node.count; ++k) {
        const int f = order_[static_cast<size_t>(k)];
        const Vec3 q = closest_point_on_triangle(p, V_.row(F_(f, 0)).transpose(), V_.row(F_(f, 1)).transpose(),
                                                 V_.row(F_(f, 2)).transpose());
        const double d2 = (q - p).squaredNorm();
        if (d2 < best2) {
          best2 = d2;
          result.point = q;
          result.face = f;
        }
      }
      continue;
    }
    const Node& l = nodes_[static_cast<size_t>(node.left)];
    const Node& r = nodes_[static_cast<size_t>(node.right)];
    // Visit the nearer child first (pushed last).
    if (box_distance2(l) < box_distance2(r)) {
      stack.push_back(node.right);
      stack.push_back(node.left);
    } else {
      stack.push_back(node.left);
      stack.push_back(node.right);
    }
  }
  result.distance = std::sqrt(best2);
  return result;
}

}  // namespace polyskel::polycut::detail
