// SPDX-License-Identifier: GPL-3.0-or-later
#include "registration/detail/kd_tree.h"

#include <algorithm>
#include <numeric>

namespace polyskel::registration::detail {

KdTree::KdTree(const Eigen::MatrixX3d& points) {
  points_.resize(static_cast<size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) points_[static_cast<size_t>(i)] = points.row(i).transpose();
  order_.resize(points_.size());
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  if (!points_.empty()) build(0, static_cast<int>(points_.size()));
}

int KdTree::build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({begin, end, -1, 0.0, -1, -1});
  if (end - begin <= kLeafSize) return id;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = -low;
  for (int i = begin; i < end; ++i) {
    low = low.cwiseMin(points_[static_cast<size_t>(order_[static_cast<size_t>(i)])]);
    high = high.cwiseMax(points_[static_cast<size_t>(order_[static_cast<size_t>(i)])]);
  }
  int axis = 0;
  (high - low).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end, [&](int a, int b) {
    const double pa = points_[static_cast<size_t>(a)](axis), pb = points_[static_cast<size_t>(b)](axis);
    return pa != pb ? pa < pb : a < b;
  });
  const double split = points_[static_cast<size_t>(order_[static_cast<size_t>(middle)])](axis);
  const int left = build(begin, middle);
  const int right = build(middle, end);
  nodes_[static_cast<size_t>(id)].axis = axis;
  nodes_[static_cast<size_t>(id)].split = split;
  nodes_[static_cast<size_t>(id)].left = left;
  nodes_[static_cast<size_t>(id)].right = right;
  return id;
}

void KdTree::search(int node_id, const Eigen::Vector3d& query, int& best, double& best_squared) const {
  const Node& node = nodes_[static_cast<size_t>(node_id)];
  if (node.axis < 0) {
    for (int i = node.begin; i < node.end; ++i) {
      const int p = order_[static_cast<size_t>(i)];
      const double d = (points_[static_cast<size_t>(p)] - query).squaredNorm();
      if (d < best_squared || (d == best_squared && p < best)) {
        best_squared = d;
        best = p;
      }
    }
    return;
  }
  const double offset = query(node.axis) - node.split;
  const int near = offset < 0.0 ? node.left : node.right;
  const int far = offset < 0.0 ? node.right : node.left;
  search(near, query, best, best_squared);
  if (offset * offset <= best_squared) search(far, query, best, best_squared);
}

int KdTree::nearest(const Eigen::Vector3d& query) const {
  int best = -1;
  double best_squared = 1e300;
  search(0, query, best, best_squared);
  return best;
}

}  // namespace polyskel::registration::detail
