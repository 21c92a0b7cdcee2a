// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/hex_meshing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "polycut/volume_test_support.h"
#include "polyskel/io/volume_io.h"
#include "polyskel/polycut/hex_quality.h"
#include "polyskel/polycut/map_distortion.h"
#include "polyskel/polycut/polycube_volume.h"

namespace polyskel::polycut {
namespace {

PolycubeVolumeOptions small_hex_options() {
  PolycubeVolumeOptions options;
  options.quantization.target_hex_count = 400;  // seconds per shape
  options.hex_meshing.padding = 0.0;            // the grid itself: one hex per quantised cell
  return options;
}

class HexMeshOnShape : public ::testing::TestWithParam<int> {};

TEST_P(HexMeshOnShape, hexes_are_positive_and_the_boundary_lies_on_the_input) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[static_cast<size_t>(GetParam())];
  SCOPED_TRACE(shape.name);
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const PolycubeVolumeResult result = run_polycube_volume(shape.mesh, labeling, small_hex_options());
  ASSERT_TRUE(result.has_hex);
  // Quantised PolyCube: every chart vertex exactly on an integer plane, nothing inverted.
  for (int f = 0; f < shape.mesh.n_faces(); ++f) {
    const int axis = label_axis(labeling(f));
    for (int k = 0; k < 3; ++k) {
      const double x = result.quantized.V(shape.mesh.F(f, k), axis);
      EXPECT_EQ(x, std::round(x));
    }
  }
  EXPECT_EQ(result.quantized.n_inverted_tets, 0);
  EXPECT_EQ(result.quantized.n_flipped_faces, 0);
  // The grid is the quantised PolyCube: its cell count is the quantised volume.
  EXPECT_EQ(result.hex.hexes.H.rows(), result.quantized.n_hexes);
  EXPECT_GT(result.hex.hexes.H.rows(), 100);
  EXPECT_EQ(result.hex.n_unlocated_vertices, 0);
  EXPECT_EQ(result.hex_quality.n_inverted, 0);
  EXPECT_GT(result.hex_quality.min, 0.0);
  EXPECT_LE(result.hex_quality.mean, 1.0);
  // Boundary vertices are on input triangles; the quads chord the input within a cell size.
  EXPECT_LE(result.hausdorff.boundary_vertices_to_surface, 1e-9 * result.input_diagonal);
  EXPECT_LE(result.hausdorff_rel, 0.05);
  EXPECT_LE(result.hausdorff.surface_to_boundary, result.quantized.hex_size);
  // The map distortion is finite and >= its optimum.
  EXPECT_GE(result.distortion.angle, 1.0);
  EXPECT_GE(result.distortion.area, 1.0);
  EXPECT_LE(result.distortion.stretch, 1.0);
  EXPECT_GT(result.distortion.stretch, 0.0);
  EXPECT_EQ(result.distortion.n_degenerate, 0);
}

INSTANTIATE_TEST_SUITE_P(Shapes, HexMeshOnShape, ::testing::Range(0, 5),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return test::volume_test_shapes()[static_cast<size_t>(param_info.param)].name;
                         });

TEST_P(HexMeshOnShape, locating_in_the_polycube_through_the_exact_inverse_gives_the_same_grid) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[static_cast<size_t>(GetParam())];
  SCOPED_TRACE(shape.name);
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  PolycubeVolumeOptions options = small_hex_options();
  options.build_hex_mesh = false;
  PolycubeVolumeResult located = run_polycube_volume(shape.mesh, labeling, options);
  PolycubeVolumeResult exact = located;
  build_polycube_hex_mesh(located, options);
  options.hex_meshing.location = HexMeshingOptions::Location::exact_inverse;
  build_polycube_hex_mesh(exact, options);
  // The inverse of the separable map is exact at the plane integers and between them.
  for (Eigen::Index v = 0; v < exact.polycube_tets.V.rows(); v += 7) {
    const Vec3 p = exact.polycube_tets.V.row(v).transpose();
    EXPECT_LE((grid_to_polycube(exact.quantized, polycube_to_grid(exact.quantized, p)) - p).norm(),
              1e-12 * exact.input_diagonal);
  }
  // Same cells (the exact image of the PolyCube is the union of its quantised cells), positive
  // hexes, boundary on the input.
  EXPECT_EQ(exact.hex.hexes.H.rows(), located.hex.hexes.H.rows());
  EXPECT_EQ(exact.hex.n_unlocated_vertices, 0);
  EXPECT_EQ(exact.hex_quality.n_inverted, 0);
  EXPECT_GT(exact.hex_quality.min, 0.0);
  EXPECT_LE(exact.hausdorff.boundary_vertices_to_surface, 1e-9 * exact.input_diagonal);
  EXPECT_LE(exact.hausdorff_rel, 0.05);
}

TEST_P(HexMeshOnShape, the_exact_inverse_where_the_quantised_tets_fold_keeps_the_grid_elsewhere) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[static_cast<size_t>(GetParam())];
  SCOPED_TRACE(shape.name);
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  PolycubeVolumeOptions options = small_hex_options();
  options.build_hex_mesh = false;
  options.hex_smoothing.enabled = false;  // the located grid itself
  PolycubeVolumeResult straight = run_polycube_volume(shape.mesh, labeling, options);
  PolycubeVolumeResult folded = straight;
  build_polycube_hex_mesh(straight, options);
  options.hex_meshing.location = HexMeshingOptions::Location::exact_inverse_where_folded;
  // Nothing folds on these shapes: the same hex vertices as the straight location.
  PolycubeVolumeResult unfolded = folded;
  build_polycube_hex_mesh(unfolded, options);
  ASSERT_EQ(unfolded.quantized.flipped_triangles.rows(), 0);
  EXPECT_EQ(unfolded.hex.hexes.V, straight.hex.hexes.V);
  // Pretend every fifth surface triangle flipped: those regions switch to the exact inverse, the
  // grid keeps its cells, every point is located, the hexes stay positive and on the input.
  folded.quantized = quantize_polycube(folded.polycube_tets, folded.surface.F, folded.labeling, folded.planes,
                                       options.quantization);
  Eigen::MatrixX3i pretended(folded.surface.F.rows() / 5, 3);
  for (Eigen::Index f = 0; f < pretended.rows(); ++f) pretended.row(f) = folded.surface.F.row(5 * f);
  folded.quantized.flipped_triangles = pretended;
  folded.hex = build_hex_mesh(folded.tets, folded.polycube_tets.V, folded.quantized, folded.surface.n_vertices(),
                              options.hex_meshing);
  EXPECT_EQ(folded.hex.hexes.H.rows(), straight.hex.hexes.H.rows());
  EXPECT_EQ(folded.hex.n_unlocated_vertices, 0);
  const ScaledJacobianStats quality = scaled_jacobian_stats(hex_scaled_jacobians(folded.hex.hexes));
  EXPECT_EQ(quality.n_inverted, 0);
  const HausdorffDistance distance = hausdorff_distance(folded.surface, folded.hex.hexes.V, folded.hex.boundary_quads);
  EXPECT_LE(distance.boundary_vertices_to_surface, 1e-9 * folded.input_diagonal);
}

TEST(HexMesh, explicit_hex_size_on_a_unit_box_gives_its_volume_in_cells) {
  const TriMesh box = test::voxel_surface({{0, 0, 0}}, 3);
  const Labeling labeling = test::closest_axis_labeling(box);
  PolycubeVolumeOptions options;
  options.quantization.hex_size = 0.25;
  options.hex_meshing.padding = 0.0;
  const PolycubeVolumeResult result = run_polycube_volume(box, labeling, options);
  // An axis-aligned unit box is its own PolyCube (up to the deformation's translation/shrink).
  const int n = static_cast<int>(std::round(std::cbrt(static_cast<double>(result.hex.hexes.H.rows()))));
  EXPECT_EQ(n * n * n, result.hex.hexes.H.rows());
  EXPECT_NEAR(n, 4, 1);
  EXPECT_GT(result.hex_quality.min, 0.9);  // an axis-aligned grid in a box
}

TEST(HexMesh, padding_adds_one_positive_hex_per_boundary_quad) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[1];
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  PolycubeVolumeOptions options = small_hex_options();
  options.hex_meshing.padding = 0.25;
  const PolycubeVolumeResult result = run_polycube_volume(shape.mesh, labeling, options);
  EXPECT_EQ(result.hex.hexes.H.rows(), result.quantized.n_hexes + result.hex.boundary_quads.rows());
  EXPECT_EQ(result.hex_quality.n_inverted, 0);
  EXPECT_LE(result.hausdorff.boundary_vertices_to_surface, 1e-9 * result.input_diagonal);
}

TEST(HexMesh, medit_and_vtk_round_trip) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[1];
  const PolycubeVolumeResult result =
      run_polycube_volume(shape.mesh, test::closest_axis_labeling(shape.mesh), small_hex_options());
  const auto dir = std::filesystem::temp_directory_path() / "polyskel_hex_round_trip";
  std::filesystem::create_directories(dir);
  io::write_medit(dir / "hex.mesh", result.hex.hexes, result.hex.boundary_quads);
  const io::VolumeMesh back = io::read_medit(dir / "hex.mesh");
  EXPECT_TRUE((back.V.array() == result.hex.hexes.V.array()).all());  // %.17g: bitwise
  EXPECT_EQ(back.H, result.hex.hexes.H);
  EXPECT_EQ(back.quads, result.hex.boundary_quads);
  io::write_vtk(dir / "hex.vtk", result.hex.hexes, {{"scaled_jacobian", result.hex_scaled_jacobian}});
  const io::VolumeMesh vtk = io::read_vtk(dir / "hex.vtk");
  EXPECT_EQ(vtk.H, result.hex.hexes.H);
  EXPECT_LE((vtk.V - result.hex.hexes.V).cwiseAbs().maxCoeff(), 1e-12 * result.input_diagonal);
  std::filesystem::remove_all(dir);
}

TEST(HexQuality, scaled_jacobian_of_known_hexes) {
  HexMesh cube;
  cube.V.resize(8, 3);
  cube.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  cube.H.resize(1, 8);
  cube.H << 0, 1, 2, 3, 4, 5, 6, 7;
  EXPECT_NEAR(hex_scaled_jacobians(cube)(0), 1.0, 1e-15);
  HexMesh sheared = cube;  // top face shifted by 1 along x: corner angle 45 degrees
  for (int v = 4; v < 8; ++v) sheared.V(v, 0) += 1.0;
  EXPECT_NEAR(hex_scaled_jacobians(sheared)(0), std::sqrt(0.5), 1e-12);
  HexMesh mirrored = cube;
  mirrored.H << 0, 3, 2, 1, 4, 7, 6, 5;  // wrong winding: inverted
  EXPECT_NEAR(hex_scaled_jacobians(mirrored)(0), -1.0, 1e-15);
  const ScaledJacobianStats stats = scaled_jacobian_stats(Eigen::VectorXd::LinSpaced(101, 0.0, 1.0));
  EXPECT_NEAR(stats.p01, 0.01, 1e-12);
  EXPECT_EQ(stats.n_inverted, 1);  // 0 counts as inverted
}

TEST(MapDistortion, identity_scaling_and_anisotropic_stretch) {
  const TriMesh mesh = test::grid_cube(4);
  const MapDistortion identity = map_distortion(mesh, mesh.V);
  EXPECT_NEAR(identity.angle, 1.0, 1e-12);
  EXPECT_NEAR(identity.area, 1.0, 1e-12);
  EXPECT_NEAR(identity.stretch, 1.0, 1e-12);
  const MapDistortion scaled = map_distortion(mesh, 3.0 * mesh.V);  // global scale is normalised away
  EXPECT_NEAR(scaled.area, 1.0, 1e-12);
  EXPECT_NEAR(scaled.stretch, 1.0, 1e-12);
  // A flat square stretched 2x along x, 0.5x along y: s = (2, 0.5) on every triangle.
  TriMesh square;
  square.V.resize(4, 3);
  square.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  square.F.resize(2, 3);
  square.F << 0, 1, 2, 0, 2, 3;
  Eigen::MatrixX3d mapped = square.V;
  mapped.col(0) *= 2.0;
  mapped.col(1) *= 0.5;
  const MapDistortion stretched = map_distortion(square, mapped);
  EXPECT_NEAR(stretched.angle, (4.0 + 0.25) / 2.0, 1e-12);
  EXPECT_NEAR(stretched.area, 1.0, 1e-12);
  EXPECT_NEAR(stretched.stretch, 1.0 / std::sqrt((0.25 + 4.0) / 2.0), 1e-12);
}

}  // namespace
}  // namespace polyskel::polycut
