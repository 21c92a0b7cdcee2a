// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/topology_report.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "polyskel/core/union_find.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/geometry/mesh_measures.h"

namespace polyskel::geometry {

namespace {

/// Number of fans the faces around v form, joined across the manifold edges at v.
int count_fans(const TriMesh& mesh, const MeshAdjacency& adjacency, int v) {
  const auto faces = adjacency.vertex_faces.row(v);
  if (faces.size() <= 1) return static_cast<int>(faces.size());
  UnionFind fans(static_cast<int>(faces.size()));
  auto local = [&](int f) {
    return static_cast<int>(std::lower_bound(faces.begin(), faces.end(), f) - faces.begin());
  };
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int e = adjacency.face_edges(f, k);
      if (adjacency.edges(e, 0) != v && adjacency.edges(e, 1) != v) continue;
      const int g = adjacency.face_faces(f, k);
      if (g >= 0) fans.unite(local(f), local(g));
    }
  int n_fans = 0;
  for (int i = 0; i < static_cast<int>(faces.size()); ++i) n_fans += fans.find(i) == i;
  (void)mesh;
  return n_fans;
}

/// Does face f traverse edge (a -> b)?
bool traverses(const TriMesh& mesh, int f, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (mesh.F(f, k) == a && mesh.F(f, (k + 1) % 3) == b) return true;
  return false;
}

}  // namespace

std::string TopologyReport::first_defect() const {
  if (n_faces == 0) return "the mesh has no faces";
  if (n_nonmanifold_edges > 0)
    return "the mesh is not edge-manifold (" + std::to_string(n_nonmanifold_edges) +
           " edges with more than two faces)";
  if (n_nonmanifold_vertices > 0)
    return "the mesh is not vertex-manifold (" + std::to_string(n_nonmanifold_vertices) +
           " pinched vertices)";
  if (!closed) return "the mesh is open (" + std::to_string(n_border_edges) + " border edges)";
  if (!oriented)
    return "the mesh is not consistently oriented (" + std::to_string(n_inconsistent_edges) +
           " edges)";
  return "";
}

TopologyReport compute_topology_report(const TriMesh& mesh) {
  return compute_topology_report(mesh, build_adjacency(mesh));
}

TopologyReport compute_topology_report(const TriMesh& mesh, const MeshAdjacency& adjacency) {
  TopologyReport report;
  report.n_vertices = mesh.n_vertices();
  report.n_faces = mesh.n_faces();
  report.n_edges = adjacency.n_edges();
  report.bounding_box = bounding_box(mesh.V);

  for (int e = 0; e < adjacency.n_edges(); ++e) {
    const int n = adjacency.edge_faces.row_size(e);
    if (n == 1) ++report.n_border_edges;
    if (n > 2) ++report.n_nonmanifold_edges;
    if (n == 2) {
      const auto faces = adjacency.edge_faces.row(e);
      const int a = adjacency.edges(e, 0), b = adjacency.edges(e, 1);
      if (traverses(mesh, faces[0], a, b) == traverses(mesh, faces[1], a, b))
        ++report.n_inconsistent_edges;
    }
  }

  const Eigen::VectorXd areas = face_areas(mesh);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const bool repeated = mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) ||
                          mesh.F(f, 2) == mesh.F(f, 0);
    if (repeated || !(areas(f) > 0.0)) ++report.n_degenerate_faces;
  }

  int n_used = 0;
  UnionFind components(mesh.n_vertices());
  for (int f = 0; f < mesh.n_faces(); ++f) {
    components.unite(mesh.F(f, 0), mesh.F(f, 1));
    components.unite(mesh.F(f, 1), mesh.F(f, 2));
  }
  // Per-component Euler characteristic gives the genus of each closed component.
  std::map<int, std::array<long, 3>> vef;  // root -> (V, E, F)
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const int fans = count_fans(mesh, adjacency, v);
    if (fans == 0) {
      ++report.n_isolated_vertices;
      continue;
    }
    ++n_used;
    if (fans > 1) ++report.n_nonmanifold_vertices;
    vef[components.find(v)][0]++;
  }
  for (int e = 0; e < adjacency.n_edges(); ++e) vef[components.find(adjacency.edges(e, 0))][1]++;
  for (int f = 0; f < mesh.n_faces(); ++f) vef[components.find(mesh.F(f, 0))][2]++;
  report.n_components = static_cast<int>(vef.size());
  report.euler_characteristic = n_used - report.n_edges + report.n_faces;
  for (const auto& [root, counts] : vef) {
    const long chi = counts[0] - counts[1] + counts[2];
    report.genus += static_cast<int>(std::max(0L, (2 - chi) / 2));
  }

  // Exact duplicates: sort vertex indices by position.
  std::vector<int> order(static_cast<size_t>(mesh.n_vertices()));
  std::iota(order.begin(), order.end(), 0);
  auto position_less = [&](int a, int b) {
    for (int c = 0; c < 3; ++c)
      if (mesh.V(a, c) != mesh.V(b, c)) return mesh.V(a, c) < mesh.V(b, c);
    return a < b;
  };
  std::sort(order.begin(), order.end(), position_less);
  for (size_t i = 1; i < order.size(); ++i)
    if (mesh.V.row(order[i]) == mesh.V.row(order[i - 1])) ++report.n_duplicate_vertices;

  report.closed = report.n_border_edges == 0 && report.n_faces > 0;
  report.edge_manifold = report.n_nonmanifold_edges == 0;
  report.vertex_manifold = report.n_nonmanifold_vertices == 0;
  report.oriented = report.n_inconsistent_edges == 0;
  report.signed_volume = signed_volume(mesh);
  return report;
}

}  // namespace polyskel::geometry
