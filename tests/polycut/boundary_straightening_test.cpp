// SPDX-License-Identifier: GPL-3.0-or-later
// Boundary straightening: turning points removed by local re-cuts, validity and charts kept,
// nothing changed where nothing improves.

#include <gtest/gtest.h>

#include "labeling_test_support.h"
#include "polyskel/polycut/boundary_straightening.h"
#include "polyskel/polycut/labeling_constraints.h"
#include "polyskel/polycut/polycut_labeling.h"

using namespace polyskel;
using namespace polyskel::polycut;

TEST(BoundaryStraightening, removes_zero_length_polycube_edges_when_asked) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  const Labeling tongue = test::tongue_cube_labeling(cube, n);
  const auto before = summarize_labeling(cube.mesh, tongue);
  ASSERT_EQ(before.n_zero_length_edges, 2);
  const auto adjacency = geometry::build_adjacency(cube.mesh);
  const PolycubeEnergy problem(cube.mesh, adjacency, {});

  Labeling labels = tongue;
  const auto stats = straighten_turning_points(cube.mesh, adjacency, problem, labels, {});
  const auto after = summarize_labeling(cube.mesh, labels);
  EXPECT_EQ(stats.defects_before, before.n_turning_points + 2);
  EXPECT_EQ(stats.defects_after, 0);
  EXPECT_TRUE(after.valid);
  EXPECT_EQ(after.n_turning_points, 0);
  EXPECT_EQ(after.n_zero_length_edges, 0);

  // The thesis' criterion alone counts the turning points only.
  BoundaryStraighteningOptions thesis_only;
  thesis_only.remove_zero_length_edges = false;
  Labeling thesis_labels = tongue;
  EXPECT_EQ(straighten_turning_points(cube.mesh, adjacency, problem, thesis_labels, {}, {}, thesis_only).defects_before,
            before.n_turning_points);
}

TEST(BoundaryStraightening, removes_the_turning_points_of_a_hook_and_keeps_the_charts) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  Labeling labels = test::hooked_cube_labeling(cube, n);
  const auto before = summarize_labeling(cube.mesh, labels);
  ASSERT_TRUE(before.valid);
  ASSERT_GT(before.n_turning_points, 0);

  const auto adjacency = geometry::build_adjacency(cube.mesh);
  const PolycubeEnergy problem(cube.mesh, adjacency, {});
  const Labeling start = labels;
  const auto stats = straighten_turning_points(cube.mesh, adjacency, problem, labels, {});
  const auto after = summarize_labeling(cube.mesh, labels);
  EXPECT_EQ(stats.defects_before, before.n_turning_points);
  EXPECT_EQ(stats.defects_after, 0);
  EXPECT_GT(stats.moves_kept, 0);
  EXPECT_TRUE(after.valid);
  EXPECT_EQ(after.n_turning_points, 0);
  EXPECT_EQ(after.n_turning_points_persistence, 0);
  EXPECT_LE(after.n_charts, before.n_charts);
  // Only the +X side, where the hook is, changed.
  for (int f = 0; f < cube.mesh.n_faces(); ++f)
    if (cube.cells[static_cast<size_t>(f)][0] != 0) {
      EXPECT_EQ(labels(f), start(f));
    }
}

TEST(BoundaryStraightening, frozen_faces_never_change) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  Labeling labels = test::hooked_cube_labeling(cube, n);
  const Labeling start = labels;
  // Freeze the whole +X side: nothing there may move, so the hook stays.
  std::vector<std::uint8_t> allowed(static_cast<size_t>(cube.mesh.n_faces()), kAllLabels);
  for (int f = 0; f < cube.mesh.n_faces(); ++f)
    if (cube.cells[static_cast<size_t>(f)][0] == 0) allowed[static_cast<size_t>(f)] = static_cast<std::uint8_t>(1u << start(f));
  const auto adjacency = geometry::build_adjacency(cube.mesh);
  const PolycubeEnergy problem(cube.mesh, adjacency, {});
  straighten_turning_points(cube.mesh, adjacency, problem, labels, allowed);
  for (int f = 0; f < cube.mesh.n_faces(); ++f)
    if (cube.cells[static_cast<size_t>(f)][0] == 0) {
      EXPECT_EQ(labels(f), start(f));
    }
  EXPECT_TRUE(summarize_labeling(cube.mesh, labels).valid);
}

TEST(BoundaryStraightening, leaves_a_monotone_labelling_alone) {
  const auto cube = test::cube_with_cells(6);
  Labeling labels = compute_closest_axis_labeling(cube.mesh);
  const Labeling start = labels;
  const auto adjacency = geometry::build_adjacency(cube.mesh);
  const PolycubeEnergy problem(cube.mesh, adjacency, {});
  const auto stats = straighten_turning_points(cube.mesh, adjacency, problem, labels, {});
  EXPECT_EQ(stats.moves_tried, 0);
  EXPECT_EQ(labels, start);
}

namespace {

/// A 6 x 6 x 1 slab with one voxel on top: the bump's four sides are valid charts of two
/// triangles each (four neighbours: the bump's top, the slab's top, the two sides next to it).
TriMesh slab_with_bump() {
  std::vector<std::array<int, 3>> voxels;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y) voxels.push_back({x, y, 0});
  voxels.push_back({2, 2, 1});
  return test::voxel_surface(voxels, 1);
}

}  // namespace

TEST(SmallCharts, a_small_chart_the_geometry_supports_is_kept) {
  // The bump's sides face their labels exactly: dissolving one would cost its whole fidelity
  // and break validity, so nothing may change even when every chart counts as small.
  const TriMesh mesh = slab_with_bump();
  const auto adjacency = geometry::build_adjacency(mesh);
  const PolycubeEnergy problem(mesh, adjacency, {});
  Labeling labels = compute_closest_axis_labeling(mesh);
  const auto before = summarize_labeling(mesh, labels);
  ASSERT_TRUE(before.valid);
  ASSERT_EQ(before.n_charts, 11);  // slab: 6; bump: top + 4 sides
  const Labeling start = labels;
  SmallChartOptions options;
  options.max_area_fraction = 1.0;
  EXPECT_EQ(remove_small_charts(mesh, adjacency, problem, labels, options), 0);
  EXPECT_EQ(labels, start);
}

TEST(SmallCharts, nothing_is_small_on_a_coarse_cad_like_cube) {
  // A 2-triangle face of a coarse cube covers 1/6 of the area: never small.
  const TriMesh mesh = test::grid_cube(1);
  const auto adjacency = geometry::build_adjacency(mesh);
  const PolycubeEnergy problem(mesh, adjacency, {});
  Labeling labels = compute_closest_axis_labeling(mesh);
  const Labeling start = labels;
  EXPECT_EQ(remove_small_charts(mesh, adjacency, problem, labels), 0);
  EXPECT_EQ(labels, start);
}

TEST(BoundaryPolish, keeps_the_structure_and_never_raises_the_plain_energy) {
  // The hook straightened with raised compactness, then polished with the plain energy:
  // same charts, boundaries, validity and turning points; energy not higher.
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  Labeling labels = test::hooked_cube_labeling(cube, n);
  const auto adjacency = geometry::build_adjacency(cube.mesh);
  const PolycubeEnergy problem(cube.mesh, adjacency, {});
  straighten_turning_points(cube.mesh, adjacency, problem, labels, {});
  const auto before = summarize_labeling(cube.mesh, labels);
  const double energy_before = problem.evaluate(labels);
  polish_boundaries(cube.mesh, adjacency, problem, labels);
  const auto after = summarize_labeling(cube.mesh, labels);
  EXPECT_EQ(after.valid, before.valid);
  EXPECT_EQ(after.n_charts, before.n_charts);
  EXPECT_EQ(after.n_boundaries, before.n_boundaries);
  EXPECT_LE(after.n_turning_points, before.n_turning_points);
  EXPECT_LE(problem.evaluate(labels), energy_before + 1e-9);
}
