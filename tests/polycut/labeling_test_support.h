// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Labellings of a subdivided cube with known structure, as in the independent checker's
// self-test (../shared/tools/polycube_check.py --selftest).

#include <set>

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

/// The closest-axis labelling of cube_with_cells(n) (n = 8) with a hook of +Y cut into its
/// +X side: the +X | +Y boundary doubles back along Z (valid, with turning points).
inline polycut::Labeling hooked_cube_labeling(const CubeCells& cube, int n) {
  std::set<std::pair<int, int>> hook = {{n - 2, 6}, {n - 3, 6}, {n - 3, 5}, {n - 3, 4}};
  for (int j = 2; j < 7; ++j) hook.insert({n - 1, j});
  polycut::Labeling labels = polycut::compute_closest_axis_labeling(cube.mesh);
  for (int f = 0; f < cube.mesh.n_faces(); ++f) {
    const auto& c = cube.cells[static_cast<size_t>(f)];
    if (c[0] == 0 && hook.count({c[1], c[2]})) labels(f) = 2;
  }
  return labels;
}

/// The closest-axis labelling of `cube` with the triangles of `cells` ((i, j) on `side`)
/// given `label`.
inline polycut::Labeling relabel_cells(const CubeCells& cube, int side, const std::set<std::pair<int, int>>& cells,
                                       int label) {
  polycut::Labeling labels = polycut::compute_closest_axis_labeling(cube.mesh);
  for (int f = 0; f < cube.mesh.n_faces(); ++f) {
    const auto& c = cube.cells[static_cast<size_t>(f)];
    if (c[0] == side && cells.count({c[1], c[2]})) labels(f) = label;
  }
  return labels;
}

/// +X side (axis 0): u = Y, w = Z. A +Y tongue two cells wide hangs from the +X/+Z edge: its
/// boundary with +X runs from the +Z chart back to it, a PolyCube edge of length zero (monotone,
/// yet not embeddable), and so does its boundary with +Z. (The tongue has two neighbours only.)
inline polycut::Labeling tongue_cube_labeling(const CubeCells& cube, int n) {
  std::set<std::pair<int, int>> tongue;
  for (int i = 3; i <= 4; ++i)
    for (int j = n / 2; j < n; ++j) tongue.insert({i, j});
  return relabel_cells(cube, 0, tongue, 2);
}

/// The closest-axis labelling of `cube` with its +X and -X sides' labels swapped. Valid by
/// every criterion of §2.3 (the swapped sides do not touch), monotone, without zero-length
/// edges, yet no PolyCube realises it: the top and bottom faces need the X and Z plane orders
/// to agree, the front and back X and Y, and the swapped sides (their normals reversed) Y
/// and Z to disagree, which no choice of three orders satisfies.
inline polycut::Labeling swapped_x_sides_cube_labeling(const CubeCells& cube) {
  polycut::Labeling labels = polycut::compute_closest_axis_labeling(cube.mesh);
  for (int f = 0; f < cube.mesh.n_faces(); ++f)
    if (labels(f) <= 1) labels(f) = 1 - labels(f);
  return labels;
}

}  // namespace polyskel::test
