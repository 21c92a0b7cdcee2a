// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_volume.h"

#include <gtest/gtest.h>

#include "polyskel/core/parallel.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polycut/volume_test_support.h"

namespace polyskel::polycut {
namespace {

class LBlockPipeline : public ::testing::TestWithParam<bool> {};

TEST_P(LBlockPipeline, gives_an_exact_polycube_and_a_valid_map) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[1];
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  PolycubeVolumeOptions options;
  options.boundary_refinement.enabled = GetParam();
  const PolycubeVolumeResult result = run_polycube_volume(shape.mesh, labeling, options);
  EXPECT_EQ(result.n_charts, 8);   // an L-block has 8 faces
  EXPECT_EQ(result.n_corners, 12); // and 12 corners
  EXPECT_EQ(result.n_polycube_edges, 18);
  EXPECT_LE(result.planarity_residual_rel, 1e-9);
  EXPECT_EQ(result.n_inverted_tets, 0);
  EXPECT_EQ(result.n_flipped_faces, 0);
  // The map's connectivity is the input's with its long edges and chart chords split: same input vertices first.
  EXPECT_EQ(result.polycube.F, result.surface.F);
  ASSERT_GE(result.surface.n_vertices(), shape.mesh.n_vertices());
  EXPECT_TRUE((result.surface.V.topRows(shape.mesh.n_vertices()).array() == shape.mesh.V.array()).all());
  EXPECT_EQ(result.surface.n_faces(),
            shape.mesh.n_faces() + 2 * (result.surface_refinement.n_split_edges + result.n_split_chords));
  EXPECT_EQ(result.polycube_tets.T, result.tets.T);
  // tets, [boundary refinement,] positioning, map, quantisation, hexes, smoothing, hex metrics
  EXPECT_EQ(result.times.size(), GetParam() ? 8u : 7u);
  // The L-block's labelling is already aligned: the refinement keeps it.
  EXPECT_EQ(result.boundary_refinement.faces_relabelled, 0);
}

INSTANTIATE_TEST_SUITE_P(PolycubeVolume, LBlockPipeline, ::testing::Values(false, true),
                         [](const auto& test_info) {
                           return test_info.param ? "with_boundary_refinement" : "without_boundary_refinement";
                         });

TEST(PolycubeVolume, chord_splitting_leaves_every_chart_triangle_a_free_vertex) {
  // A cube of 12 triangles: each face's diagonal joins two corners, so each face is split once.
  const TriMesh cube = test::voxel_surface({{0, 0, 0}}, 1);
  TriMesh surface = cube;
  Labeling labeling = test::closest_axis_labeling(cube);
  const int n_split = split_chart_chords(surface, labeling);
  EXPECT_EQ(n_split, 6);
  EXPECT_EQ(surface.n_faces(), cube.n_faces() + 2 * n_split);
  EXPECT_EQ(labeling.size(), surface.n_faces());
  EXPECT_NEAR(geometry::face_areas(surface).sum(), geometry::face_areas(cube).sum(), 1e-12);
  for (int f = 0; f < surface.n_faces(); ++f) {  // each triangle has a vertex inside its chart
    bool has_interior_vertex = false;
    for (int k = 0; k < 3; ++k) has_interior_vertex = has_interior_vertex || surface.F(f, k) >= cube.n_vertices();
    EXPECT_TRUE(has_interior_vertex);
    EXPECT_EQ(labeling(f), test::closest_axis_labeling(surface)(f));  // labels follow the geometry
  }
  EXPECT_EQ(split_chart_chords(surface, labeling), 0);  // nothing left
}

TEST(PolycubeVolume, same_result_with_one_and_two_threads) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[4];
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  Eigen::MatrixX3d one, two, hex_one, hex_two;
  PolycubeVolumeOptions options;
  options.quantization.target_hex_count = 400;
  {
    ThreadLimit limit(1);
    const PolycubeVolumeResult r = run_polycube_volume(shape.mesh, labeling, options);
    one = r.polycube_tets.V;
    hex_one = r.hex.hexes.V;
  }
  {
    ThreadLimit limit(2);
    const PolycubeVolumeResult r = run_polycube_volume(shape.mesh, labeling, options);
    two = r.polycube_tets.V;
    hex_two = r.hex.hexes.V;
  }
  EXPECT_TRUE((one.array() == two.array()).all());
  ASSERT_EQ(hex_one.rows(), hex_two.rows());
  EXPECT_TRUE((hex_one.array() == hex_two.array()).all());
}

}  // namespace
}  // namespace polyskel::polycut
