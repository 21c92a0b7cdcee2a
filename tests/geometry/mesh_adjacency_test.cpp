// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/mesh_adjacency.h"

#include <gtest/gtest.h>

#include "polyskel/core/error.h"
#include "support/shapes.h"

using namespace polyskel;

TEST(MeshAdjacency, closed_cube_has_two_faces_per_edge) {
  const TriMesh cube = test::grid_cube(3);
  const auto adjacency = geometry::build_adjacency(cube);
  EXPECT_EQ(adjacency.n_edges() * 2, cube.n_faces() * 3);
  for (int e = 0; e < adjacency.n_edges(); ++e) {
    EXPECT_TRUE(adjacency.is_manifold_edge(e));
    EXPECT_LT(adjacency.edges(e, 0), adjacency.edges(e, 1));
  }
  for (int f = 0; f < cube.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int g = adjacency.face_faces(f, k);
      ASSERT_GE(g, 0);
      // Symmetric: f is a neighbour of g across the same edge.
      bool found = false;
      for (int j = 0; j < 3; ++j) found |= adjacency.face_faces(g, j) == f;
      EXPECT_TRUE(found);
    }
}

TEST(MeshAdjacency, vertex_rows_are_sorted_and_consistent) {
  const TriMesh sphere = test::icosphere(2);
  const auto adjacency = geometry::build_adjacency(sphere);
  for (int v = 0; v < sphere.n_vertices(); ++v) {
    const auto faces = adjacency.vertex_faces.row(v);
    EXPECT_TRUE(std::is_sorted(faces.begin(), faces.end()));
    EXPECT_EQ(adjacency.vertex_vertices.row_size(v), static_cast<int>(faces.size()));
  }
}

TEST(MeshAdjacency, out_of_range_index_throws) {
  TriMesh mesh = test::grid_cube(1);
  mesh.F(0, 0) = 1000;
  EXPECT_THROW(geometry::build_adjacency(mesh), InvalidInputError);
}
