// SPDX-License-Identifier: GPL-3.0-or-later
// Boundary refinement (§2.4.3, Eq. 2.5): boundaries return to their PolyCube edges' axes, the
// chart structure stays, and an aligned labelling is left as it is.

#include <gtest/gtest.h>

#include "labeling_test_support.h"
#include "polyskel/core/error.h"
#include "polyskel/polycut/boundary_refinement.h"
#include "polyskel/polycut/polycut_labeling.h"

using namespace polyskel;
using namespace polyskel::polycut;

namespace {

/// The cube's own labelling with the +X | +Y boundary tilted: a staircase of +Y cut into the
/// +X side, deeper towards +Z (monotone, valid, same charts).
Labeling tilted_cube_labeling(const test::CubeCells& cube, int n) {
  Labeling labels = compute_closest_axis_labeling(cube.mesh);
  for (int f = 0; f < cube.mesh.n_faces(); ++f) {
    const auto [side, i, j] = cube.cells[static_cast<size_t>(f)];
    const int depth = j / 3;  // rows of +X given to +Y at height j (u = Y, w = Z on the +X side)
    if (side == 0 && i >= n - depth) labels(f) = 2;
  }
  return labels;
}

}  // namespace

TEST(BoundaryRefinement, a_tilted_boundary_returns_to_its_axis_with_the_charts_kept) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  Labeling labels = tilted_cube_labeling(cube, n);
  const auto before = summarize_labeling(cube.mesh, labels);
  ASSERT_TRUE(before.valid);
  ASSERT_EQ(before.n_charts, 6);
  ASSERT_EQ(before.n_turning_points, 0);
  ASSERT_NE(labels, compute_closest_axis_labeling(cube.mesh));

  // The cube is its own PolyCube: the tentative deformation would leave it in place.
  const auto result = refine_boundaries(cube.mesh, cube.mesh.V, labels);
  const auto after = summarize_labeling(cube.mesh, labels);
  EXPECT_TRUE(after.valid);
  EXPECT_EQ(after.n_charts, before.n_charts);
  EXPECT_EQ(after.n_corners, before.n_corners);
  EXPECT_EQ(after.n_boundaries, before.n_boundaries);
  EXPECT_EQ(after.n_turning_points, 0);
  EXPECT_GT(result.pair_moves_kept + result.corner_moves_kept, 0);
  EXPECT_LT(result.misalignment_after_deg, result.misalignment_before_deg);
  EXPECT_NEAR(result.misalignment_after_deg, 0.0, 1e-9);
  EXPECT_EQ(labels, compute_closest_axis_labeling(cube.mesh));
}

TEST(BoundaryRefinement, an_aligned_labelling_is_left_unchanged) {
  const auto cube = test::cube_with_cells(6);
  Labeling labels = compute_closest_axis_labeling(cube.mesh);
  const Labeling start = labels;
  const auto result = refine_boundaries(cube.mesh, cube.mesh.V, labels);
  EXPECT_EQ(result.faces_relabelled, 0);
  EXPECT_EQ(labels, start);
}

TEST(BoundaryRefinement, inward_oriented_input_gives_the_same_labelling) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  Labeling outward = tilted_cube_labeling(cube, n);
  Labeling inward = outward;
  TriMesh flipped = cube.mesh;
  flipped.F.col(1).swap(flipped.F.col(2));
  refine_boundaries(cube.mesh, cube.mesh.V, outward);
  refine_boundaries(flipped, flipped.V, inward);
  EXPECT_EQ(inward, outward);
}

TEST(BoundaryRefinement, rejects_mismatched_inputs) {
  const auto cube = test::cube_with_cells(4);
  Labeling labels = compute_closest_axis_labeling(cube.mesh);
  EXPECT_THROW(refine_boundaries(cube.mesh, cube.mesh.V.topRows(3), labels), InvalidInputError);
  Labeling short_labels = labels.head(5);
  EXPECT_THROW(refine_boundaries(cube.mesh, cube.mesh.V, short_labels), InvalidInputError);
}
