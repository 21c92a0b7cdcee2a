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
  EXPECT_EQ(stats.turning_points_before, before.n_turning_points);
  EXPECT_EQ(stats.turning_points_after, 0);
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
