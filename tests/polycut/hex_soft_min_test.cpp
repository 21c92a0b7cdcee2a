// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/hex_soft_min.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

namespace polyskel::polycut::detail {
namespace {

/// An n^3 grid of unit hexes (VTK order).
std::pair<Eigen::MatrixX3d, Eigen::Matrix<int, Eigen::Dynamic, 8>> grid(int n) {
  const int m = n + 1;
  auto index = [m](int i, int j, int k) { return (k * m + j) * m + i; };
  Eigen::MatrixX3d V(m * m * m, 3);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) V.row(index(i, j, k)) << i, j, k;
  Eigen::Matrix<int, Eigen::Dynamic, 8> H(n * n * n, 8);
  int h = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++h)
        H.row(h) << index(i, j, k), index(i + 1, j, k), index(i + 1, j + 1, k), index(i, j + 1, k), index(i, j, k + 1),
            index(i + 1, j, k + 1), index(i + 1, j + 1, k + 1), index(i, j + 1, k + 1);
  return {V, H};
}

TEST(HexSoftMin, two_sheared_neighbours_move_together_towards_the_grid) {
  auto [V, H] = grid(3);
  // The two interior vertices of the 4^3 lattice's middle row pushed the same way: their shared
  // hexes are sheared.
  const int a = (1 * 4 + 1) * 4 + 1, b = (1 * 4 + 1) * 4 + 2;
  V.row(a) += Eigen::RowVector3d(0.3, 0.25, 0.2);
  V.row(b) += Eigen::RowVector3d(0.3, 0.25, 0.2);
  std::vector<int> hexes(static_cast<size_t>(H.rows()));
  std::iota(hexes.begin(), hexes.end(), 0);
  const double before = smallest_scaled_jacobian(V, H, hexes);
  std::vector<PatchVertex> patch(2);
  patch[0].vertex = a;
  patch[1].vertex = b;
  for (PatchVertex& p : patch) p.directions = Eigen::Matrix3d::Identity();
  const Eigen::MatrixX3d start = V;
  const double after = maximise_soft_min_scaled_jacobian(V, H, hexes, patch);
  EXPECT_GT(after, before + 0.1);
  EXPECT_DOUBLE_EQ(after, smallest_scaled_jacobian(V, H, hexes));  // the value is the mesh's
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (v == a || v == b) continue;
    EXPECT_TRUE(V.row(v) == start.row(v));  // only the patch moves
  }
  for (int v : {a, b}) EXPECT_LT((V.row(v) - start.row(v)).cwiseAbs().maxCoeff(), 0.5);  // within the reach
}

TEST(HexSoftMin, a_vertex_moves_only_along_its_directions_and_through_its_placement) {
  auto [V, H] = grid(2);
  const int centre = (1 * 3 + 1) * 3 + 1;
  V.row(centre) << 1.3, 1.2, 1.0;  // off in x and y only
  std::vector<int> hexes(static_cast<size_t>(H.rows()));
  std::iota(hexes.begin(), hexes.end(), 0);
  PatchVertex along_x;
  along_x.vertex = centre;
  along_x.directions = Eigen::RowVector3d::UnitX();
  along_x.reach = 1.0;
  along_x.place = [](const Vec3& p) { return Vec3(p.x(), p.y(), 1.0); };  // kept on the plane z = 1
  const double before = smallest_scaled_jacobian(V, H, hexes);
  const double after = maximise_soft_min_scaled_jacobian(V, H, hexes, {along_x});
  EXPECT_GT(after, before);
  EXPECT_DOUBLE_EQ(V(centre, 1), 1.2);
  EXPECT_DOUBLE_EQ(V(centre, 2), 1.0);
  EXPECT_NEAR(V(centre, 0), 1.0, 0.05);  // x back near the grid, where the y offset is shared evenly
}

TEST(HexSoftMin, an_optimal_patch_stays) {
  auto [V, H] = grid(2);
  std::vector<int> hexes(static_cast<size_t>(H.rows()));
  std::iota(hexes.begin(), hexes.end(), 0);
  PatchVertex centre;
  centre.vertex = (1 * 3 + 1) * 3 + 1;
  centre.directions = Eigen::Matrix3d::Identity();
  const Eigen::MatrixX3d start = V;
  EXPECT_DOUBLE_EQ(maximise_soft_min_scaled_jacobian(V, H, hexes, {centre}), 1.0);
  EXPECT_LT((V - start).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace polyskel::polycut::detail
