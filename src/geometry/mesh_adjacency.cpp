// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/mesh_adjacency.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "polyskel/core/error.h"

namespace polyskel::geometry {

namespace {

CompressedRows invert_face_table(const Eigen::MatrixX3i& table, int n_rows) {
  CompressedRows rows;
  rows.offsets.assign(static_cast<size_t>(n_rows) + 1, 0);
  for (int f = 0; f < table.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++rows.offsets[static_cast<size_t>(table(f, k)) + 1];
  std::partial_sum(rows.offsets.begin(), rows.offsets.end(), rows.offsets.begin());
  rows.indices.resize(static_cast<size_t>(rows.offsets.back()));
  std::vector<int> cursor(rows.offsets.begin(), rows.offsets.end() - 1);
  // Faces are visited in ascending order, so every row comes out sorted.
  for (int f = 0; f < table.rows(); ++f)
    for (int k = 0; k < 3; ++k) rows.indices[static_cast<size_t>(cursor[static_cast<size_t>(table(f, k))]++)] = f;
  return rows;
}

}  // namespace

MeshAdjacency build_adjacency(const TriMesh& mesh) {
  const int n_vertices = mesh.n_vertices();
  const int n_faces = mesh.n_faces();
  if (n_faces > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= n_vertices))
    throw InvalidInputError("face index out of range");

  MeshAdjacency adjacency;
  // Sort the 3F half-edges by (min, max) endpoint key; equal keys are one edge.
  std::vector<std::uint64_t> keys(static_cast<size_t>(n_faces) * 3);
  for (int f = 0; f < n_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(mesh.F(f, k));
      const auto b = static_cast<std::uint64_t>(mesh.F(f, (k + 1) % 3));
      keys[static_cast<size_t>(3 * f + k)] = (std::min(a, b) << 32) | std::max(a, b);
    }
  std::vector<int> order(keys.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return keys[static_cast<size_t>(i)] != keys[static_cast<size_t>(j)]
               ? keys[static_cast<size_t>(i)] < keys[static_cast<size_t>(j)]
               : i < j;
  });

  adjacency.face_edges.resize(n_faces, 3);
  std::vector<std::array<int, 2>> edge_list;
  edge_list.reserve(keys.size() / 2 + 1);
  adjacency.edge_faces.offsets.clear();
  adjacency.edge_faces.offsets.push_back(0);
  adjacency.edge_faces.indices.reserve(keys.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const int halfedge = order[i];
    const std::uint64_t key = keys[static_cast<size_t>(halfedge)];
    if (i == 0 || key != keys[static_cast<size_t>(order[i - 1])]) {
      if (i > 0) adjacency.edge_faces.offsets.push_back(static_cast<int>(adjacency.edge_faces.indices.size()));
      edge_list.push_back({static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu)});
    }
    const int e = static_cast<int>(edge_list.size()) - 1;
    adjacency.face_edges(halfedge / 3, halfedge % 3) = e;
    adjacency.edge_faces.indices.push_back(halfedge / 3);
  }
  if (!order.empty()) adjacency.edge_faces.offsets.push_back(static_cast<int>(adjacency.edge_faces.indices.size()));

  adjacency.edges.resize(static_cast<Eigen::Index>(edge_list.size()), 2);
  for (size_t e = 0; e < edge_list.size(); ++e) {
    adjacency.edges(static_cast<Eigen::Index>(e), 0) = edge_list[e][0];
    adjacency.edges(static_cast<Eigen::Index>(e), 1) = edge_list[e][1];
  }

  adjacency.face_faces.setConstant(n_faces, 3, -1);
  for (int f = 0; f < n_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto faces = adjacency.edge_faces.row(adjacency.face_edges(f, k));
      if (faces.size() == 2) adjacency.face_faces(f, k) = faces[0] == f ? faces[1] : faces[0];
    }

  adjacency.vertex_faces = invert_face_table(mesh.F, n_vertices);

  // Vertex neighbours from the edge list (already sorted by first endpoint).
  auto& vv = adjacency.vertex_vertices;
  vv.offsets.assign(static_cast<size_t>(n_vertices) + 1, 0);
  for (const auto& edge : edge_list) {
    ++vv.offsets[static_cast<size_t>(edge[0]) + 1];
    ++vv.offsets[static_cast<size_t>(edge[1]) + 1];
  }
  std::partial_sum(vv.offsets.begin(), vv.offsets.end(), vv.offsets.begin());
  vv.indices.resize(static_cast<size_t>(vv.offsets.back()));
  std::vector<int> cursor(vv.offsets.begin(), vv.offsets.end() - 1);
  for (const auto& edge : edge_list) {
    vv.indices[static_cast<size_t>(cursor[static_cast<size_t>(edge[0])]++)] = edge[1];
    vv.indices[static_cast<size_t>(cursor[static_cast<size_t>(edge[1])]++)] = edge[0];
  }
  for (int v = 0; v < n_vertices; ++v)
    std::sort(vv.indices.begin() + vv.offsets[static_cast<size_t>(v)],
              vv.indices.begin() + vv.offsets[static_cast<size_t>(v) + 1]);
  return adjacency;
}

std::vector<int> faces_sharing_a_vertex(const TriMesh& mesh, const MeshAdjacency& adjacency,
                                        int f) {
  std::vector<int> result;
  for (int k = 0; k < 3; ++k)
    for (int g : adjacency.vertex_faces.row(mesh.F(f, k)))
      if (g != f) result.push_back(g);
  std::sort(result.begin(), result.end());
  result.erase(std::unique(result.begin(), result.end()), result.end());
  return result;
}

}  // namespace polyskel::geometry
