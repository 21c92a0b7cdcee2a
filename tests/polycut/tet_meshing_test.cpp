// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/tet_meshing.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "polyskel/core/error.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polycut/volume_test_support.h"

namespace polyskel::polycut {
namespace {

// Tet volumes sum to the enclosed volume up to rounding of a few thousand products.
constexpr double kVolumeTolerance = 1e-10;

TEST(TetMeshing, interior_of_an_l_block_keeps_the_surface_exactly) {
  const TriMesh surface = test::voxel_surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3);
  const TetMeshingResult result = tetrahedralize_interior(surface);
  ASSERT_EQ(result.n_surface_vertices, surface.n_vertices());
  ASSERT_GT(result.tets.V.rows(), surface.n_vertices());  // -q adds interior Steiner points
  EXPECT_TRUE((result.tets.V.topRows(surface.n_vertices()).array() == surface.V.array()).all());

  double volume = 0.0;
  for (int t = 0; t < result.tets.T.rows(); ++t) {
    const double v = tet_signed_volume(result.tets.V, result.tets.T, t);
    EXPECT_GT(v, 0.0);
    volume += v;
  }
  EXPECT_NEAR(volume, geometry::signed_volume(surface), kVolumeTolerance);
  EXPECT_EQ(count_inverted_tets(result.tets.V, result.tets.T), 0);

  ASSERT_EQ(result.surface_face_tet.rows(), surface.n_faces());
  for (int f = 0; f < surface.n_faces(); ++f) {
    const int t = result.surface_face_tet(f, 0), opposite = result.surface_face_tet(f, 1);
    std::array<int, 3> face{}, tet_face{};
    for (int k = 0; k < 3; ++k) {
      face[static_cast<size_t>(k)] = surface.F(f, k);
      tet_face[static_cast<size_t>(k)] = result.tets.T(t, (opposite + 1 + k) % 4);
    }
    std::sort(face.begin(), face.end());
    std::sort(tet_face.begin(), tet_face.end());
    EXPECT_EQ(face, tet_face) << "face " << f;
    // The opposite vertex is inside: behind the outward-facing triangle.
    const Vec3 a = surface.vertex(surface.F(f, 0));
    const Vec3 n = (surface.vertex(surface.F(f, 1)) - a).cross(surface.vertex(surface.F(f, 2)) - a);
    EXPECT_LT(n.dot(Vec3(result.tets.V.row(result.tets.T(t, opposite)).transpose()) - a), 0.0);
  }
}

TEST(TetMeshing, without_quality_no_interior_vertex_is_added) {
  const TriMesh surface = test::grid_cube(2);
  TetMeshingOptions options;
  options.quality = false;
  options.split_surface_chords = false;
  const TetMeshingResult result = tetrahedralize_interior(surface, options);
  EXPECT_EQ(result.tets.V.rows(), surface.n_vertices());
  EXPECT_EQ(count_inverted_tets(result.tets.V, result.tets.T), 0);
}

TEST(TetMeshing, smaller_volume_bound_gives_more_tets) {
  const TriMesh surface = test::grid_cube(3);
  TetMeshingOptions coarse, fine;
  fine.max_volume_rel = 0.2;
  EXPECT_GT(tetrahedralize_interior(surface, fine).tets.T.rows(), tetrahedralize_interior(surface, coarse).tets.T.rows());
}

TEST(TetMeshing, rejects_bad_input) {
  EXPECT_THROW(tetrahedralize_interior(TriMesh{}), InvalidInputError);
  TetMeshingOptions options;
  options.max_radius_edge_ratio = 0.5;
  EXPECT_THROW(tetrahedralize_interior(test::grid_cube(1), options), InvalidInputError);
  // Two interpenetrating cubes: TetGen detects the self-intersection.
  const TriMesh a = test::grid_cube(2);
  const TriMesh b = test::transformed(a, Eigen::Matrix3d::Identity(), Vec3(0.5, 0.3, 0.2));
  EXPECT_THROW(tetrahedralize_interior(test::merged({a, b})), TopologyError);
}

}  // namespace
}  // namespace polyskel::polycut
