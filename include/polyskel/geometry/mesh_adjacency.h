// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Edge, vertex and face adjacency of a triangle mesh, in compressed (CSR) arrays so that
/// 100K-face meshes cost a few milliseconds and no per-element allocation.

#include <span>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::geometry {

/// Compressed rows: row i is indices[offsets[i] .. offsets[i+1]).
struct CompressedRows {
  std::vector<int> offsets{0};
  std::vector<int> indices;
  [[nodiscard]] int n_rows() const { return static_cast<int>(offsets.size()) - 1; }
  [[nodiscard]] std::span<const int> row(int i) const {
    return {indices.data() + offsets[static_cast<size_t>(i)],
            static_cast<size_t>(offsets[static_cast<size_t>(i) + 1] - offsets[static_cast<size_t>(i)])};
  }
  [[nodiscard]] int row_size(int i) const {
    return offsets[static_cast<size_t>(i) + 1] - offsets[static_cast<size_t>(i)];
  }
};

/// Connectivity of a triangle mesh. Edges are undirected, stored with edges(e,0) < edges(e,1),
/// and numbered in lexicographic order of their endpoints (deterministic).
struct MeshAdjacency {
  Eigen::MatrixX2i edges;        ///< #E x 2 vertex pairs, first < second
  Eigen::MatrixX3i face_edges;   ///< #F x 3: face_edges(f,i) is the edge F(f,i) -> F(f,(i+1)%3)
  CompressedRows edge_faces;     ///< per edge, the incident faces (2 on a manifold edge)
  CompressedRows vertex_faces;   ///< per vertex, the incident faces, ascending
  CompressedRows vertex_vertices;///< per vertex, the neighbouring vertices, ascending
  /// #F x 3: the face across face_edges(f,i), or -1 on a border or non-manifold edge.
  Eigen::MatrixX3i face_faces;

  [[nodiscard]] int n_edges() const { return static_cast<int>(edges.rows()); }
  [[nodiscard]] bool is_border_edge(int e) const { return edge_faces.row_size(e) == 1; }
  [[nodiscard]] bool is_manifold_edge(int e) const { return edge_faces.row_size(e) == 2; }
};

/// Builds the adjacency of `mesh`. @throws InvalidInputError on indices out of range.
MeshAdjacency build_adjacency(const TriMesh& mesh);

/// Faces that share at least one vertex with face f (f excluded), ascending: the neighbourhood
/// used by the "no opposite labels across an edge or a vertex" rule.
std::vector<int> faces_sharing_a_vertex(const TriMesh& mesh, const MeshAdjacency& adjacency, int f);

}  // namespace polyskel::geometry
