// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// A small static 3-d tree for nearest-neighbour queries (ICP baseline). Median splits on the
/// widest axis, leaves of up to kLeafSize points, exact nearest neighbour (ties: lower index).

#include <vector>

#include <Eigen/Core>

namespace polyskel::registration::detail {

class KdTree {
 public:
  explicit KdTree(const Eigen::MatrixX3d& points);
  /// Index of the point nearest to `query` (points must not be empty).
  [[nodiscard]] int nearest(const Eigen::Vector3d& query) const;

 private:
  static constexpr int kLeafSize = 8;
  struct Node {
    int begin = 0, end = 0;     ///< range of order_
    int axis = -1;              ///< -1: leaf
    double split = 0.0;
    int left = -1, right = -1;  ///< children
  };
  int build(int begin, int end);
  void search(int node, const Eigen::Vector3d& query, int& best, double& best_squared) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace polyskel::registration::detail
