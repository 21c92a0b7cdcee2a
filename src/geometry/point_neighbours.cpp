// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/point_neighbours.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace polyskel::geometry {

std::vector<double> kth_neighbour_distances(const Eigen::MatrixX3d& points, const std::vector<Eigen::Index>& queries,
                                            int k, double cell, int rings) {
  std::vector<double> out(queries.size(), -1.0);
  if (points.rows() == 0 || k < 1 || !(cell > 0.0)) return out;
  const Eigen::RowVector3d lo = points.colwise().minCoeff();
  using Key = std::int64_t;
  const auto key_of = [&](const Eigen::RowVector3d& p, int dx, int dy, int dz) -> Key {
    const Key x = static_cast<Key>(std::floor((p.x() - lo.x()) / cell)) + dx;
    const Key y = static_cast<Key>(std::floor((p.y() - lo.y()) / cell)) + dy;
    const Key z = static_cast<Key>(std::floor((p.z() - lo.z()) / cell)) + dz;
    return (x * 2097152 + y) * 2097152 + z;  // 21 bits per axis
  };
  std::unordered_map<Key, std::vector<Eigen::Index>> grid;
  grid.reserve(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) grid[key_of(points.row(i), 0, 0, 0)].push_back(i);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size(), 256), [&](const auto& range) {
    std::vector<double> d2;
    for (std::size_t q = range.begin(); q < range.end(); ++q) {
      const Eigen::RowVector3d p = points.row(queries[q]);
      d2.clear();
      for (int dx = -rings; dx <= rings; ++dx)
        for (int dy = -rings; dy <= rings; ++dy)
          for (int dz = -rings; dz <= rings; ++dz) {
            const auto it = grid.find(key_of(p, dx, dy, dz));
            if (it == grid.end()) continue;
            for (const Eigen::Index j : it->second) {
              const double d = (points.row(j) - p).squaredNorm();
              if (d > 0.0) d2.push_back(d);
            }
          }
      if (static_cast<int>(d2.size()) < k) continue;
      std::nth_element(d2.begin(), d2.begin() + (k - 1), d2.end());
      out[q] = std::sqrt(d2[static_cast<std::size_t>(k) - 1]);
    }
  });
  return out;
}

}  // namespace polyskel::geometry
