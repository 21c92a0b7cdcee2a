// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_positioning.h"

#include <gtest/gtest.h>

#include "polyskel/core/error.h"
#include "polyskel/core/parallel.h"
#include "polyskel/polycut/polycube_edge_orientation.h"
#include "polycut/volume_test_support.h"

namespace polyskel::polycut {
namespace {

// §2.5's exact PolyCube: chart coordinates are equal by construction, the issue asks <= 1e-9 of
// the bounding-box diagonal.
constexpr double kPlanarityTolerance = 1e-9;

class PolycubePositioningOnShape : public ::testing::TestWithParam<int> {};

TEST_P(PolycubePositioningOnShape, gives_an_exact_polycube_without_inverted_tets) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[static_cast<size_t>(GetParam())];
  SCOPED_TRACE(shape.name);
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const TetMeshingResult volume = tetrahedralize_interior(shape.mesh);
  const PolycubePositioningResult result = position_polycube(shape.mesh, volume, labeling);
  const double diagonal = geometry::bounding_box(shape.mesh.V).diagonal();

  EXPECT_LE(result.planarity_residual, kPlanarityTolerance * diagonal);
  EXPECT_EQ(result.n_inverted_tets, 0);
  EXPECT_EQ(result.n_flipped_faces, 0);
  EXPECT_LT(result.normal_deviation_deformed_deg, result.normal_deviation_input_deg);
  // Each chart vertex lies on its chart's plane; corners (three planes) sit on their intersection.
  for (int f = 0; f < shape.mesh.n_faces(); ++f) {
    const int chart = result.chart_of_face(f);
    const PolycubePlane& plane = result.planes[static_cast<size_t>(result.plane_of_chart[static_cast<size_t>(chart)])];
    EXPECT_EQ(plane.axis, label_axis(labeling(f)));
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(result.V(shape.mesh.F(f, k), plane.axis) - plane.coordinate), kPlanarityTolerance * diagonal);
  }
  // Every face polygon turns as an embedded face does (4 per outer loop, -4 per hole).
  for (const auto& [turning, expected] : polycube_face_turnings(shape.mesh, labeling, result.V)) EXPECT_EQ(turning, expected);
  // The PolyCube keeps the size of the input (Eq. 2.4 preserves edge lengths).
  const double polycube_diagonal = geometry::bounding_box(result.V).diagonal();
  EXPECT_GT(polycube_diagonal, 0.7 * diagonal);
  EXPECT_LT(polycube_diagonal, 1.3 * diagonal);
}

INSTANTIATE_TEST_SUITE_P(Shapes, PolycubePositioningOnShape, ::testing::Range(0, 5),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return test::volume_test_shapes()[static_cast<size_t>(param_info.param)].name;
                         });

TEST(PolycubeDeformation, turns_normals_towards_their_labels) {
  const TriMesh mesh = test::rotated_and_perturbed(test::voxel_surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3), 10.0, 0.01);
  const Labeling labeling = test::closest_axis_labeling(mesh);
  const TetMeshingResult volume = tetrahedralize_interior(mesh);
  const PolycubeDeformationResult result = deform_towards_polycube(mesh, volume, labeling);
  EXPECT_LT(result.normal_deviation_after_deg, 0.5 * result.normal_deviation_before_deg);
  EXPECT_EQ(result.n_inverted_tets, 0);
}

TEST(PolycubePositioning, same_result_with_one_and_two_threads) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[1];
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const TetMeshingResult volume = tetrahedralize_interior(shape.mesh);
  Eigen::MatrixX3d one, two;
  {
    ThreadLimit limit(1);
    one = position_polycube(shape.mesh, volume, labeling).V;
  }
  {
    ThreadLimit limit(2);
    two = position_polycube(shape.mesh, volume, labeling).V;
  }
  EXPECT_TRUE((one.array() == two.array()).all());
}

TEST(PolycubePositioning, rejects_labellings_no_polycube_can_realise) {
  const TriMesh mesh = test::grid_cube(2);
  const TetMeshingResult volume = tetrahedralize_interior(mesh);
  Labeling wrong_size = Labeling::Zero(3);
  EXPECT_THROW(position_polycube(mesh, volume, wrong_size), InvalidInputError);
  Labeling out_of_range = test::closest_axis_labeling(mesh);
  out_of_range(0) = 6;
  EXPECT_THROW(position_polycube(mesh, volume, out_of_range), InvalidInputError);
  Labeling opposite = test::closest_axis_labeling(mesh);
  opposite(0) = opposite_label(opposite(0));  // a -X triangle in the +X face
  EXPECT_THROW(position_polycube(mesh, volume, opposite), InvalidInputError);
}

}  // namespace
}  // namespace polyskel::polycut
