// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/subdivision.h"

#include <algorithm>
#include <map>
#include <vector>

namespace polyskel::geometry {

TriMesh subdivide_midpoint(const TriMesh& mesh) {
  std::map<std::pair<int, int>, int> midpoint;
  std::vector<Vec3> points;
  points.reserve(static_cast<size_t>(mesh.n_vertices() + 3 * mesh.n_faces() / 2));
  for (int v = 0; v < mesh.n_vertices(); ++v) points.push_back(mesh.vertex(v));
  auto mid = [&](int a, int b) {
    auto [it, inserted] = midpoint.emplace(std::minmax(a, b), static_cast<int>(points.size()));
    if (inserted) points.push_back(0.5 * (mesh.vertex(a) + mesh.vertex(b)));
    return it->second;
  };
  TriMesh out;
  out.F.resize(4 * mesh.n_faces(), 3);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.F.row(4 * f + 0) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return out;
}

}  // namespace polyskel::geometry
