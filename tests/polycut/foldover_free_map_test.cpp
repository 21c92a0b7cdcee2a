// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/foldover_free_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <vector>

namespace polyskel::polycut::detail {
namespace {

/// An n^3 grid of unit cubes, each cut into 6 tets around its main diagonal, the reference of a
/// 3D map; X = the grid with vertices `pushed` moved through a neighbour (inverting their tets).
struct TangledGrid {
  std::vector<MapSimplex<3>> tets;
  Eigen::MatrixX3d X;
  Eigen::Matrix<char, Eigen::Dynamic, 3> free_mask;  // interior vertices
};

Eigen::Matrix3d edge_matrix(const MapSimplex<3>& tet, const Eigen::MatrixX3d& X) {
  Eigen::Matrix3d edges;
  for (int c = 0; c < 3; ++c) edges.col(c) = (X.row(tet.vertices[static_cast<size_t>(c + 1)]) - X.row(tet.vertices[0])).transpose();
  return edges;
}

TangledGrid tangled_grid(int n, const std::vector<std::array<int, 3>>& pushed) {
  const int m = n + 1;
  auto index = [m](int i, int j, int k) { return (k * m + j) * m + i; };
  TangledGrid grid;
  grid.X.resize(m * m * m, 3);
  grid.free_mask = Eigen::Matrix<char, Eigen::Dynamic, 3>::Zero(m * m * m, 3);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        grid.X.row(index(i, j, k)) << i, j, k;
        if (i > 0 && j > 0 && k > 0 && i < n && j < n && k < n) grid.free_mask.row(index(i, j, k)).setOnes();
      }
  // The 6 tets of a cube around its diagonal 0 -> 7 (corner c = bits x, y, z).
  const std::array<std::array<int, 4>, 6> cube_tets{{{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& local : cube_tets) {
          MapSimplex<3> tet;
          for (int c = 0; c < 4; ++c)
            tet.vertices[static_cast<size_t>(c)] = index(i + (local[static_cast<size_t>(c)] & 1),
                                                         j + (local[static_cast<size_t>(c)] >> 1 & 1),
                                                         k + (local[static_cast<size_t>(c)] >> 2 & 1));
          Eigen::Matrix3d edges = edge_matrix(tet, grid.X);
          if (edges.determinant() < 0.0) {
            std::swap(tet.vertices[2], tet.vertices[3]);
            edges = edge_matrix(tet, grid.X);
          }
          tet.axes = {0, 1, 2};
          EXPECT_TRUE(set_reference<3>(tet, edges));
          grid.tets.push_back(tet);
        }
  for (const auto& [i, j, k] : pushed) grid.X.row(index(i, j, k)) += Eigen::RowVector3d(1.3, 0.9, 1.1);
  return grid;
}

int n_inverted(const std::vector<MapSimplex<3>>& tets, const Eigen::MatrixX3d& X) {
  int n = 0;
  for (const MapSimplex<3>& t : tets) n += edge_matrix(t, X).determinant() > 0.0 ? 0 : 1;
  return n;
}

TEST(FoldoverFreeMap, local_untangling_untangles_like_the_whole_map) {
  TangledGrid grid = tangled_grid(6, {{2, 2, 2}, {4, 3, 4}});
  ASSERT_GT(n_inverted(grid.tets, grid.X), 0);
  MapEnergyOptions whole{.theta = 0.5, .max_lbfgs_iterations = 100};
  MapEnergyOptions local = whole;
  local.local_untangling_rings = 2;
  Eigen::MatrixX3d X_whole = grid.X, X_local = grid.X;
  const FoldoverFreeStats s_whole = optimise_foldover_free<3>(grid.tets, grid.free_mask, X_whole, whole);
  const FoldoverFreeStats s_local = optimise_foldover_free<3>(grid.tets, grid.free_mask, X_local, local);
  EXPECT_EQ(s_whole.n_inverted_after, 0);
  EXPECT_EQ(s_local.n_inverted_after, 0);
  EXPECT_EQ(n_inverted(grid.tets, X_local), 0);
  // Untangled, the last pass minimises the true energy: it ends near the whole map's minimum.
  EXPECT_LT(s_local.energy_after, 1.01 * s_whole.energy_after);
  // Fixed entries keep their values.
  for (Eigen::Index v = 0; v < grid.X.rows(); ++v) {
    if (grid.free_mask(v, 0) == 0) {
      EXPECT_EQ(X_local.row(v), grid.X.row(v));
    }
  }
}

TEST(FoldoverFreeMap, result_does_not_depend_on_the_order_of_the_simplices) {
  TangledGrid grid = tangled_grid(5, {{2, 2, 2}});
  std::vector<MapSimplex<3>> shuffled(grid.tets.rbegin(), grid.tets.rend());
  std::rotate(shuffled.begin(), shuffled.begin() + 37, shuffled.end());
  const MapEnergyOptions options{.theta = 0.5, .max_lbfgs_iterations = 100, .local_untangling_rings = 2};
  Eigen::MatrixX3d X_in_order = grid.X, X_shuffled = grid.X;
  (void)optimise_foldover_free<3>(grid.tets, grid.free_mask, X_in_order, options);
  (void)optimise_foldover_free<3>(shuffled, grid.free_mask, X_shuffled, options);
  EXPECT_EQ(n_inverted(grid.tets, X_in_order), 0);
  EXPECT_TRUE(X_in_order == X_shuffled);  // the energy sorts them along a space-filling curve
}

TEST(FoldoverFreeMap, vertices_with_some_axes_fixed_move_along_the_others_only) {
  // Every other interior vertex may move in x and y only: the gradient of an energy mixing
  // vertices with three free axes (gathered together) and with fewer (gathered one by one).
  TangledGrid grid = tangled_grid(5, {{2, 2, 2}});
  std::vector<char> partial(static_cast<size_t>(grid.X.rows()), 0);
  for (Eigen::Index v = 1; v < grid.X.rows(); v += 2)  // odd i (6 vertices a row); the pushed one has i = 2
    if (grid.free_mask(v, 0) != 0) {
      grid.free_mask(v, 2) = 0;
      partial[static_cast<size_t>(v)] = 1;
    }
  ASSERT_GT(std::count(partial.begin(), partial.end(), 1), 0);
  Eigen::MatrixX3d X = grid.X;
  const FoldoverFreeStats stats =
      optimise_foldover_free<3>(grid.tets, grid.free_mask, X, MapEnergyOptions{.theta = 0.5, .max_lbfgs_iterations = 100});
  EXPECT_EQ(stats.n_inverted_after, 0);
  EXPECT_EQ(n_inverted(grid.tets, X), 0);
  // The untangled grid is the minimum (J = I: shape 3, volume 2 per unit weight, theta 0.5), and
  // every vertex can go back to it.
  double weight = 0.0;
  for (const MapSimplex<3>& t : grid.tets) weight += t.weight;
  EXPECT_LT(stats.energy_after, 1.001 * 2.5 * weight);
  for (Eigen::Index v = 0; v < grid.X.rows(); ++v) {
    if (grid.free_mask(v, 0) == 0) {
      EXPECT_EQ(X.row(v), grid.X.row(v));
    }
    if (partial[static_cast<size_t>(v)] != 0) {
      EXPECT_EQ(X(v, 2), grid.X(v, 2));
    }
  }
}

}  // namespace
}  // namespace polyskel::polycut::detail
