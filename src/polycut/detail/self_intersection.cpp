// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/self_intersection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include <tetgen.h>

namespace polyskel::polycut::detail {

namespace {

/// The sign of the orientation of a, b, c, d with Shewchuk's adaptive exact predicate (TetGen's,
/// initialised by find_self_intersection). Exact because TetGen decides with it whether facets
/// intersect: a floating-point orientation reads the round-off of the midpoints split into nearly
/// coplanar triangles (surface_refinement.h, split_chart_chords) as crossings that are not there.
double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  std::array<double, 3> pa{a.x(), a.y(), a.z()}, pb{b.x(), b.y(), b.z()}, pc{c.x(), c.y(), c.z()},
      pd{d.x(), d.y(), d.z()};
  return ::orient3d(pa.data(), pb.data(), pc.data(), pd.data());
}

int sign(double x) { return (x > 0.0) - (x < 0.0); }

/// Segment pq crosses triangle abc in its interior (strict on both).
bool segment_crosses_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int sp = sign(orient(a, b, c, p)), sq = sign(orient(a, b, c, q));
  if (sp == 0 || sq == 0 || sp == sq) return false;
  const int s1 = sign(orient(p, q, a, b)), s2 = sign(orient(p, q, b, c)), s3 = sign(orient(p, q, c, a));
  return s1 != 0 && s1 == s2 && s2 == s3;
}

bool triangles_cross(const TriMesh& mesh, int f, int g) {
  std::array<int, 3> shared_in_f{-1, -1, -1};
  int n_shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (mesh.F(f, i) == mesh.F(g, j)) {
        shared_in_f[static_cast<size_t>(i)] = j;
        ++n_shared;
      }
  if (n_shared >= 2) return n_shared == 3;  // a duplicated triangle crosses; an edge neighbour cannot
  auto p = [&](int face, int k) { return mesh.vertex(mesh.F(face, k)); };
  auto edge_crosses = [&](int from, int e, int to) {
    return segment_crosses_triangle(p(from, e), p(from, (e + 1) % 3), p(to, 0), p(to, 1), p(to, 2));
  };
  auto edge_has_shared = [&](int face, int e) {
    for (int k : {e, (e + 1) % 3}) {
      const int v = mesh.F(face, k);
      for (int i = 0; i < 3; ++i)
        if (mesh.F(face == f ? g : f, i) == v) return true;
    }
    return false;
  };
  for (int e = 0; e < 3; ++e) {
    if (!edge_has_shared(f, e) && edge_crosses(f, e, g)) return true;
    if (!edge_has_shared(g, e) && edge_crosses(g, e, f)) return true;
  }
  return false;
}

}  // namespace

std::optional<std::pair<int, int>> find_self_intersection(const TriMesh& mesh) {
  const int n_faces = mesh.n_faces();
  if (n_faces == 0) return std::nullopt;
  Eigen::MatrixX3d lo(n_faces, 3), hi(n_faces, 3);
  double mean_extent = 0.0;
  for (int f = 0; f < n_faces; ++f) {
    for (int c = 0; c < 3; ++c) {
      lo(f, c) = std::min({mesh.V(mesh.F(f, 0), c), mesh.V(mesh.F(f, 1), c), mesh.V(mesh.F(f, 2), c)});
      hi(f, c) = std::max({mesh.V(mesh.F(f, 0), c), mesh.V(mesh.F(f, 1), c), mesh.V(mesh.F(f, 2), c)});
    }
    mean_extent += (hi.row(f) - lo.row(f)).maxCoeff();
  }
  mean_extent /= n_faces;
  const Vec3 origin = lo.colwise().minCoeff().transpose();
  const Vec3 box_extent = hi.colwise().maxCoeff().transpose() - origin;
  const double extent = box_extent.maxCoeff();
  // The static filter bound of the exact predicate, from the coordinate ranges (as TetGen does).
  ::exactinit(0, 0, 0, box_extent.x(), box_extent.y(), box_extent.z());
  const double cell = std::max({2.0 * mean_extent, extent / 256.0, 1e-300});
  auto cell_of = [&](double x, int c) { return static_cast<long>(std::floor((x - origin(c)) / cell)); };
  auto key = [](long x, long y, long z) { return (x * 73856093L) ^ (y * 19349663L) ^ (z * 83492791L); };

  // Cells -> triangles; duplicates across cells are avoided by testing a pair only in the lowest
  // cell common to both bounding boxes.
  std::unordered_map<long, std::vector<int>> grid;
  std::vector<std::array<long, 6>> range(static_cast<size_t>(n_faces));
  for (int f = 0; f < n_faces; ++f) {
    auto& r = range[static_cast<size_t>(f)];
    for (int c = 0; c < 3; ++c) {
      r[static_cast<size_t>(c)] = cell_of(lo(f, c), c);
      r[static_cast<size_t>(c + 3)] = cell_of(hi(f, c), c);
    }
    for (long x = r[0]; x <= r[3]; ++x)
      for (long y = r[1]; y <= r[4]; ++y)
        for (long z = r[2]; z <= r[5]; ++z) grid[key(x, y, z)].push_back(f);
  }
  for (int f = 0; f < n_faces; ++f) {
    const auto& r = range[static_cast<size_t>(f)];
    for (long x = r[0]; x <= r[3]; ++x)
      for (long y = r[1]; y <= r[4]; ++y)
        for (long z = r[2]; z <= r[5]; ++z) {
          const auto it = grid.find(key(x, y, z));
          for (int g : it->second) {
            if (g <= f) continue;
            const auto& s = range[static_cast<size_t>(g)];
            if (std::max(r[0], s[0]) != x || std::max(r[1], s[1]) != y || std::max(r[2], s[2]) != z) continue;
            bool overlap = true;
            for (int c = 0; c < 3; ++c) overlap = overlap && lo(f, c) <= hi(g, c) && lo(g, c) <= hi(f, c);
            if (overlap && triangles_cross(mesh, f, g)) return std::make_pair(f, g);
          }
        }
  }
  return std::nullopt;
}

}  // namespace polyskel::polycut::detail
