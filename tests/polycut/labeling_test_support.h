// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Labellings of a subdivided cube with known structure, as in the independent checker's
// self-test (../shared/tools/polycube_check.py --selftest).

#include "polyskel/polycut/graphcut_labeling.h"
#include "support/shapes.h"

namespace polyskel::test {

/// grid_cube(n) plus, per triangle, (side, i, j): the cube side it lies on (label order) and
/// its cell along the side's two other axes (u = axis+1, w = axis+2, cyclic).
struct CubeCells {
  TriMesh mesh;
  std::vector<std::array<int, 3>> cells;
};

inline CubeCells cube_with_cells(int n) {
  CubeCells out;
  out.mesh = grid_cube(n);
  for (int f = 0; f < out.mesh.n_faces(); ++f) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 3; ++k) c += out.mesh.vertex(out.mesh.F(f, k)) / 3.0;
    const Vec3 e1 = out.mesh.vertex(out.mesh.F(f, 1)) - out.mesh.vertex(out.mesh.F(f, 0));
    const Vec3 e2 = out.mesh.vertex(out.mesh.F(f, 2)) - out.mesh.vertex(out.mesh.F(f, 0));
    const Vec3 normal = e1.cross(e2);
    int axis = 0;
    normal.cwiseAbs().maxCoeff(&axis);
    const int side = 2 * axis + (normal(axis) < 0 ? 1 : 0);
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    out.cells.push_back({side, static_cast<int>(c(u) * n), static_cast<int>(c(w) * n)});
  }
  return out;
}

}  // namespace polyskel::test
