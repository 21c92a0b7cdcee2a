// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/mesh_genus.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "polyskel/core/union_find.h"
#include "polyskel/geometry/topology_report.h"

namespace polyskel::skeleton::detail {

namespace {

struct HalfEdge {
  std::uint64_t key;  // (smaller vertex, larger vertex)
  int corner;         // 3 f + k: face f's edge from corner k to corner k + 1
};

}  // namespace

int closed_manifold_genus(const TriMesh& mesh) {
  const int n_faces = mesh.n_faces(), n_vertices = mesh.n_vertices();
  if (n_faces == 0) return -1;
  for (int f = 0; f < n_faces; ++f)
    if (mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) || mesh.F(f, 2) == mesh.F(f, 0)) {
      // Faces with a repeated vertex: the full report decides what their edges are.
      const geometry::TopologyReport topo = geometry::compute_topology_report(mesh);
      return topo.closed && topo.edge_manifold && topo.vertex_manifold ? topo.genus : -1;
    }
  std::vector<HalfEdge> half(static_cast<std::size_t>(3) * static_cast<std::size_t>(n_faces));
  for (int f = 0; f < n_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(mesh.F(f, k)), b = static_cast<std::uint64_t>(mesh.F(f, (k + 1) % 3));
      half[static_cast<std::size_t>(3 * f + k)] = {std::min(a, b) << 32 | std::max(a, b), 3 * f + k};
    }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  // Closed and edge-manifold: every edge has exactly two faces. Their corners at each end
  // vertex are then one fan; a vertex whose corners form more than one fan is pinched.
  const auto vertex_of = [&](int corner) { return mesh.F(corner / 3, corner % 3); };
  const auto next_corner = [](int corner) { return corner - corner % 3 + (corner % 3 + 1) % 3; };
  UnionFind fans(3 * n_faces);
  for (std::size_t i = 0; i < half.size(); i += 2) {
    if (i + 1 >= half.size() || half[i].key != half[i + 1].key) return -1;       // a border edge
    if (i + 2 < half.size() && half[i + 2].key == half[i].key) return -1;         // more than two faces
    const int c = half[i].corner, d = half[i + 1].corner;
    const int c_next = next_corner(c), d_next = next_corner(d);
    // Corner c sits at c's edge start; the twin's corner at the same vertex is d or d_next.
    if (vertex_of(c) == vertex_of(d)) {
      fans.unite(c, d);
      fans.unite(c_next, d_next);
    } else {
      fans.unite(c, d_next);
      fans.unite(c_next, d);
    }
  }
  std::vector<char> used(static_cast<std::size_t>(n_vertices), 0);
  int used_vertices = 0, n_fans = 0;
  for (int c = 0; c < 3 * n_faces; ++c) {
    n_fans += fans.find(c) == c ? 1 : 0;
    char& u = used[static_cast<std::size_t>(vertex_of(c))];
    used_vertices += u ? 0 : 1;
    u = 1;
  }
  if (n_fans != used_vertices) return -1;  // a pinched vertex
  // Euler characteristic V - E + F per component (vertices joined by faces).
  UnionFind parts(n_vertices);
  for (int f = 0; f < n_faces; ++f) {
    parts.unite(mesh.F(f, 0), mesh.F(f, 1));
    parts.unite(mesh.F(f, 1), mesh.F(f, 2));
  }
  std::vector<long> chi(static_cast<std::size_t>(n_vertices), 0);
  for (int v = 0; v < n_vertices; ++v)
    if (used[static_cast<std::size_t>(v)]) chi[static_cast<std::size_t>(parts.find(v))] += 1;
  for (int f = 0; f < n_faces; ++f) chi[static_cast<std::size_t>(parts.find(mesh.F(f, 0)))] += 1;
  for (std::size_t i = 0; i < half.size(); i += 2) chi[static_cast<std::size_t>(parts.find(vertex_of(half[i].corner)))] -= 1;
  int genus = 0;
  for (int v = 0; v < n_vertices; ++v)
    if (parts.find(v) == v && used[static_cast<std::size_t>(v)]) genus += static_cast<int>(std::max(0L, (2 - chi[static_cast<std::size_t>(v)]) / 2));
  return genus;
}

}  // namespace polyskel::skeleton::detail
