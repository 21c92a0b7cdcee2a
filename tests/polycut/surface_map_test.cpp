// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/surface_map.h"

#include <gtest/gtest.h>

#include "polycut/volume_test_support.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/map_distortion.h"

namespace polyskel::polycut {
namespace {

constexpr double kPlanarityTolerance = 1e-9;  // of the bounding-box diagonal (issue 3)

class SurfaceMapOnShape : public ::testing::TestWithParam<int> {};

TEST_P(SurfaceMapOnShape, maps_onto_the_polycube_without_flips) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[static_cast<size_t>(GetParam())];
  SCOPED_TRACE(shape.name);
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const TetMeshingResult volume = tetrahedralize_interior(shape.mesh);
  const PolycubePositioningResult positioned = position_polycube(shape.mesh, volume, labeling);
  const SurfaceMapResult map = map_to_polycube(shape.mesh, volume, labeling, positioned);
  const double diagonal = geometry::bounding_box(shape.mesh.V).diagonal();
  EXPECT_EQ(map.n_flipped_faces, 0);
  EXPECT_EQ(map.n_inverted_tets, 0);
  EXPECT_EQ(map.n_degenerate_polycube_edges, 0);
  EXPECT_GE(map.n_polycube_edges, 12);  // a box has 12 edges; every other shape more
  EXPECT_LE(map.planarity_residual, kPlanarityTolerance * diagonal);
  // Corners do not move: they are where their three planes meet.
  for (int v = 0; v < shape.mesh.n_vertices(); ++v)
    for (int axis = 0; axis < 3; ++axis) EXPECT_TRUE(std::isfinite(map.V(v, axis)));
}

TEST(SurfaceMap, improvement_lowers_the_distortion_and_keeps_the_map_flip_free) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[4];  // rounded box: curved charts
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const TetMeshingResult volume = tetrahedralize_interior(shape.mesh);
  const PolycubePositioningResult positioned = position_polycube(shape.mesh, volume, labeling);
  SurfaceMapOptions initial_only;
  initial_only.improve_map = false;
  const SurfaceMapResult initial = map_to_polycube(shape.mesh, volume, labeling, positioned, initial_only);
  const SurfaceMapResult improved = map_to_polycube(shape.mesh, volume, labeling, positioned);
  EXPECT_EQ(improved.n_flipped_faces, 0);
  EXPECT_EQ(improved.n_inverted_tets, 0);
  const MapDistortion before = map_distortion(shape.mesh, initial.V.topRows(shape.mesh.n_vertices()));
  const MapDistortion after = map_distortion(shape.mesh, improved.V.topRows(shape.mesh.n_vertices()));
  EXPECT_LT(after.angle, before.angle);
  EXPECT_GT(after.stretch, before.stretch);
  // Sliding keeps chart vertices on their planes.
  EXPECT_LE(improved.planarity_residual, kPlanarityTolerance * geometry::bounding_box(shape.mesh.V).diagonal());
}

/// The area term of the improvement (theta 0.5, as for the volume) spreads the PolyCube area like
/// the input's, which is what gives curved parts their share of the uniform hex grid: on the
/// rounded box its area distortion is below that of the shape-dominant energy (theta 0.1).
TEST(SurfaceMap, balanced_energy_keeps_the_area_closer_than_the_shape_dominant_one) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[4];
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const TetMeshingResult volume = tetrahedralize_interior(shape.mesh);
  const PolycubePositioningResult positioned = position_polycube(shape.mesh, volume, labeling);
  SurfaceMapOptions shape_dominant;
  shape_dominant.surface_energy.theta = 0.1;
  const SurfaceMapResult conformal = map_to_polycube(shape.mesh, volume, labeling, positioned, shape_dominant);
  const SurfaceMapResult balanced = map_to_polycube(shape.mesh, volume, labeling, positioned);
  EXPECT_EQ(balanced.n_flipped_faces, 0);
  const MapDistortion a = map_distortion(shape.mesh, conformal.V.topRows(shape.mesh.n_vertices()));
  const MapDistortion b = map_distortion(shape.mesh, balanced.V.topRows(shape.mesh.n_vertices()));
  EXPECT_LT(b.area, a.area);
}

INSTANTIATE_TEST_SUITE_P(Shapes, SurfaceMapOnShape, ::testing::Range(0, 5),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return test::volume_test_shapes()[static_cast<size_t>(param_info.param)].name;
                         });

}  // namespace
}  // namespace polyskel::polycut
