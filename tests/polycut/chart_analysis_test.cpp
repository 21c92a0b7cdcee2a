// SPDX-License-Identifier: GPL-3.0-or-later
// Chart analysis and turning points agree with the independent checker's definitions: the
// same hand-made labellings as its self-test, with the same verdicts.

#include <gtest/gtest.h>

#include <set>

#include "labeling_test_support.h"
#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/polycut_labeling.h"
#include "polyskel/polycut/turning_points.h"

using namespace polyskel;
using namespace polyskel::polycut;

using test::relabel_cells;

TEST(ChartAnalysis, cube_labelled_by_normals_is_valid_and_monotone) {
  for (int n : {1, 5}) {
    const TriMesh cube = test::grid_cube(n);
    const auto s = summarize_labeling(cube, compute_closest_axis_labeling(cube));
    EXPECT_TRUE(s.valid);
    EXPECT_EQ(s.n_charts, 6);
    EXPECT_EQ(s.n_corners, 8);
    EXPECT_EQ(s.n_boundaries, 12);
    EXPECT_EQ(s.n_turning_points, 0);
    EXPECT_EQ(s.n_turning_points_strict, 0);
    EXPECT_NEAR(s.fidelity_mean_deg, 0.0, 1e-9);
  }
}

TEST(ChartAnalysis, hook_on_an_edge_is_valid_with_two_turning_points) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  // +X side (axis 0): u = Y, w = Z. The hook hangs from the +X/+Y edge (Y index n-1).
  const Labeling labels = test::hooked_cube_labeling(cube, n);
  const auto s = summarize_labeling(cube.mesh, labels);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.n_charts, 6);
  EXPECT_EQ(s.n_turning_points_strict, 2);
  EXPECT_EQ(s.n_turning_points_persistence, 2);
  EXPECT_GT(s.n_turning_points, 0);
}

TEST(ChartAnalysis, island_is_a_loop_chart_with_one_neighbour) {
  const auto cube = test::cube_with_cells(8);
  std::set<std::pair<int, int>> island;
  for (int i = 2; i <= 4; ++i)
    for (int j = 2; j <= 4; ++j) island.insert({i, j});
  const Labeling labels = relabel_cells(cube, 0, island, 2);
  const auto adjacency = geometry::build_adjacency(cube.mesh);
  const auto analysis = analyze_charts(cube.mesh, adjacency, labels);
  EXPECT_EQ(analysis.n_charts(), 7);
  EXPECT_FALSE(analysis.valid());
  EXPECT_EQ(analysis.n_charts_with_few_neighbours, 1);
  int loops = 0;
  for (const auto& b : analysis.boundaries) loops += b.loop;
  EXPECT_EQ(loops, 1);
  const auto s = summarize_labeling(cube.mesh, labels);
  EXPECT_EQ(s.n_turning_points_strict, 2);
  EXPECT_EQ(s.n_turning_points_persistence, 2);
}

TEST(ChartAnalysis, opposite_island_and_diagonal_contacts_are_invalid) {
  const auto cube = test::cube_with_cells(8);
  std::set<std::pair<int, int>> island;
  for (int i = 2; i <= 4; ++i)
    for (int j = 2; j <= 4; ++j) island.insert({i, j});
  const auto opposite = summarize_labeling(cube.mesh, relabel_cells(cube, 0, island, 1));
  EXPECT_EQ(opposite.n_opposite_edge_adjacencies, 1);
  EXPECT_FALSE(opposite.valid);

  Labeling labels = relabel_cells(cube, 0, {{2, 2}, {2, 3}, {3, 2}, {3, 3}}, 2);
  for (int f = 0; f < cube.mesh.n_faces(); ++f) {
    const auto& c = cube.cells[static_cast<size_t>(f)];
    if (c[0] == 0 && c[1] >= 4 && c[1] <= 5 && c[2] >= 4 && c[2] <= 5) labels(f) = 3;
  }
  const auto diagonal = summarize_labeling(cube.mesh, labels);
  EXPECT_EQ(diagonal.n_opposite_vertex_adjacencies, 1);
  EXPECT_EQ(diagonal.n_corners, 9);
  EXPECT_EQ(diagonal.n_corners_bad_valence, 1);
  EXPECT_FALSE(diagonal.valid);
}

TEST(ChartAnalysis, tongue_hanging_from_one_chart_has_a_zero_length_edge) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  // +X side (axis 0): u = Y, w = Z. A +Y tongue hangs from the +X/+Z edge (Z index n-1). Its
  // boundary with +X runs from the +Z chart back to it (an edge along Z of length zero), and
  // its boundary with +Z from +X back to +X (along X, zero as well).
  const Labeling labels = test::tongue_cube_labeling(cube, n);
  const ChartAnalysis analysis = analyze_charts(cube.mesh, geometry::build_adjacency(cube.mesh), labels);
  std::set<std::pair<int, std::set<int>>> degenerate;  // (axis, labels of the two charts)
  for (int b : zero_length_boundaries(analysis)) {
    const ChartBoundary& edge = analysis.boundaries[static_cast<size_t>(b)];
    degenerate.insert({edge.axis, {analysis.chart_label[static_cast<size_t>(edge.chart_a)],
                                   analysis.chart_label[static_cast<size_t>(edge.chart_b)]}});
  }
  const std::set<std::pair<int, std::set<int>>> expected{{2, {0, 2}}, {0, {2, 4}}};
  EXPECT_EQ(degenerate, expected);
  EXPECT_EQ(summarize_labeling(cube.mesh, labels).n_zero_length_edges, 2);
  // The cube labelled by its normals has none.
  EXPECT_EQ(summarize_labeling(cube.mesh, compute_closest_axis_labeling(cube.mesh)).n_zero_length_edges, 0);
}
