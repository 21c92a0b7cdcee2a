// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/volume_surface.h"

#include <gtest/gtest.h>

#include <cmath>

#include "polyskel/core/error.h"

namespace polyskel::render {
namespace {

// An n x n x n grid of unit hexes, VTK order.
HexMesh hex_grid(int n) {
  HexMesh m;
  const int s = n + 1;
  m.V.resize(s * s * s, 3);
  const auto id = [s](int x, int y, int z) { return x + s * (y + s * z); };
  for (int z = 0; z < s; ++z)
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) m.V.row(id(x, y, z)) << x, y, z;
  m.H.resize(n * n * n, 8);
  int h = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x, ++h)
        m.H.row(h) << id(x, y, z), id(x + 1, y, z), id(x + 1, y + 1, z), id(x, y + 1, z), id(x, y, z + 1),
            id(x + 1, y, z + 1), id(x + 1, y + 1, z + 1), id(x, y + 1, z + 1);
  return m;
}

double signed_volume(const TriMesh& m) {
  double v = 0.0;
  for (int f = 0; f < m.n_faces(); ++f)
    v += m.vertex(m.F(f, 0)).dot(m.vertex(m.F(f, 1)).cross(m.vertex(m.F(f, 2)))) / 6.0;
  return v;
}

TEST(HexScaledJacobian, cube_is_one_shear_is_cosine_inversion_negative) {
  HexMesh cube = hex_grid(1);
  EXPECT_NEAR(hex_scaled_jacobians(cube)(0), 1.0, 1e-12);
  // Shear the top face by t along x: the worst corner has edges (1,0,0) and (t,0,1)/|.|,
  // so the scaled Jacobian is 1 / sqrt(1 + t^2).
  HexMesh sheared = cube;
  constexpr double kT = 0.75;
  for (int v = 4; v < 8; ++v) sheared.V(sheared.H(0, v), 0) += kT;
  EXPECT_NEAR(hex_scaled_jacobians(sheared)(0), 1.0 / std::sqrt(1.0 + kT * kT), 1e-12);
  // Mirror the hex: every corner is left-handed.
  HexMesh mirrored = cube;
  mirrored.V.col(0) *= -1.0;
  EXPECT_NEAR(hex_scaled_jacobians(mirrored)(0), -1.0, 1e-12);
  // A collapsed edge counts as degenerate (0).
  HexMesh collapsed = cube;
  collapsed.V.row(collapsed.H(0, 1)) = collapsed.V.row(collapsed.H(0, 0));
  EXPECT_EQ(hex_scaled_jacobians(collapsed)(0), 0.0);
}

TEST(HexBoundary, grid_boundary_quads_are_outward) {
  const HexMesh grid = hex_grid(3);
  const VolumeBoundary b = hex_boundary(grid);
  EXPECT_EQ(b.surface.n_faces(), 2 * 6 * 9);  // 54 quads
  EXPECT_NEAR(signed_volume(b.surface), 27.0, 1e-9);
  ASSERT_EQ(b.cell.size(), static_cast<std::size_t>(b.surface.n_faces()));
  for (std::size_t k = 0; k < b.polygon.size(); k += 2) EXPECT_EQ(b.polygon[k], b.polygon[k + 1]);
  HexMesh bad = grid;
  bad.H(0, 0) = 999;
  EXPECT_THROW(hex_boundary(bad), InvalidInputError);
}

TEST(TetBoundary, two_tets_share_a_face) {
  TetMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  m.T.resize(2, 4);
  m.T << 0, 1, 2, 3, 1, 2, 3, 4;
  // orient the second one positively
  const auto vol = [&](int t) {
    const Vec3 a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)), c = m.V.row(m.T(t, 2)), d = m.V.row(m.T(t, 3));
    return (b - a).dot((c - a).cross(d - a));
  };
  if (vol(1) < 0) std::swap(m.T(1, 0), m.T(1, 1));
  const VolumeBoundary b = tet_boundary(m);
  EXPECT_EQ(b.surface.n_faces(), 6);
  EXPECT_NEAR(signed_volume(b.surface), (vol(0) + std::abs(vol(1))) / 6.0, 1e-12);
}

}  // namespace
}  // namespace polyskel::render
