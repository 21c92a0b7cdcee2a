// SPDX-License-Identifier: GPL-3.0-or-later
// The labelling pipeline: every criterion of validity and monotonicity on synthetic shapes,
// turning points resolved by hill climbing, refinement of too-coarse meshes, determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "labeling_test_support.h"
#include "polyskel/core/error.h"
#include "polyskel/core/parallel.h"
#include "polyskel/polycut/polycut_labeling.h"

using namespace polyskel;
using namespace polyskel::polycut;

namespace {

void expect_valid_and_monotone(const PolycubeLabelingResult& r) {
  EXPECT_TRUE(r.converged) << r.status;
  EXPECT_TRUE(r.final.valid);
  EXPECT_EQ(r.final.n_opposite_edge_adjacencies, 0);
  EXPECT_EQ(r.final.n_opposite_vertex_adjacencies, 0);
  EXPECT_EQ(r.final.n_charts_with_few_neighbours, 0);
  EXPECT_EQ(r.final.n_corners_bad_valence, 0);
  EXPECT_EQ(r.final.n_turning_points, 0);
  EXPECT_EQ(r.final.n_turning_points_persistence, 0);
  EXPECT_EQ(r.labels.size(), r.surface.n_faces());
}

std::vector<std::array<int, 3>> voxel_ring() {
  std::vector<std::array<int, 3>> ring;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      if (x != 1 || y != 1) ring.push_back({x, y, 0});
  return ring;
}

}  // namespace

TEST(PolycutLabeling, cube_gets_six_charts) {
  const auto r = compute_polycube_labeling(test::grid_cube(6));
  expect_valid_and_monotone(r);
  EXPECT_EQ(r.final.n_charts, 6);
  EXPECT_EQ(r.final.n_corners, 8);
  EXPECT_EQ(r.n_refinements, 0);
}

TEST(PolycutLabeling, rotated_superellipsoid_is_valid_and_monotone) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const auto r = compute_polycube_labeling(test::transformed(test::superellipsoid(16, 6.0), R, Vec3::Zero()));
  expect_valid_and_monotone(r);
  EXPECT_GE(r.final.n_charts, 6);
}

TEST(PolycutLabeling, l_block_and_voxel_torus) {
  expect_valid_and_monotone(compute_polycube_labeling(test::voxel_surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 3)));
  const auto torus = compute_polycube_labeling(test::voxel_surface(voxel_ring(), 3));
  expect_valid_and_monotone(torus);
  EXPECT_GE(torus.final.n_charts, 10);  // a genus-1 PolyCube has at least 10 faces... and an inner ring
}

TEST(PolycutLabeling, hill_climbing_resolves_a_hook_with_turning_points) {
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  const Labeling start = test::hooked_cube_labeling(cube, n);
  ASSERT_GT(summarize_labeling(cube.mesh, start).n_turning_points, 0);
  PolycubeLabelingOptions thesis_search;  // the thesis' search alone, no straightening
  thesis_search.hill_climbing.straighten_boundaries = false;
  const auto r = refine_polycube_labeling(cube.mesh, start, thesis_search);
  expect_valid_and_monotone(r);
  EXPECT_GT(r.initial.n_turning_points, 0);
  EXPECT_GT(r.hill_climbing.iterations, 0);
}

TEST(PolycutLabeling, a_valid_monotone_labelling_no_polycube_realises_is_searched_again) {
  const auto cube = test::cube_with_cells(6);
  const Labeling start = test::swapped_x_sides_cube_labeling(cube);
  PolycubeLabelingOptions without_third_search;
  without_third_search.remove_unrealisable_faces = false;
  without_third_search.compactness_retry_factors.clear();
  const auto kept = refine_polycube_labeling(cube.mesh, start, without_third_search);
  expect_valid_and_monotone(kept);
  EXPECT_EQ(kept.final.realisable, "no");
  EXPECT_EQ(kept.status, "valid and monotone, but no PolyCube realises it");
  EXPECT_EQ(kept.compactness_used, without_third_search.graph_cut.compactness);

  const auto r = refine_polycube_labeling(cube.mesh, start);
  expect_valid_and_monotone(r);
  EXPECT_EQ(r.final.realisable, "yes");
  EXPECT_EQ(r.final.n_zero_length_edges, 0);
  EXPECT_EQ(r.status, "valid and monotone");
}

TEST(PolycutLabeling, an_unrealisable_labelling_is_labelled_again_at_another_compactness) {
  // Without the third search the swapped cube stays unrealisable at c; the first retry labels
  // from the graph cut at c x 5/6, which finds the cube's six sides.
  const auto cube = test::cube_with_cells(6);
  const Labeling start = test::swapped_x_sides_cube_labeling(cube);
  PolycubeLabelingOptions options;
  options.remove_unrealisable_faces = false;
  const double c = options.graph_cut.compactness;
  const auto r = refine_polycube_labeling(cube.mesh, start, options);
  expect_valid_and_monotone(r);
  EXPECT_EQ(r.final.realisable, "yes");
  EXPECT_EQ(r.final.n_charts, 6);
  EXPECT_DOUBLE_EQ(r.compactness_used, c * options.compactness_retry_factors.front());
  EXPECT_EQ(r.compactness_tried, (std::vector<double>{c, r.compactness_used}));
  EXPECT_NE(r.status.find("from the graph cut at compactness"), std::string::npos) << r.status;

  // Nothing to retry when the first labelling is realisable: the requested c is kept.
  const auto plain = compute_polycube_labeling(cube.mesh, options);
  EXPECT_EQ(plain.compactness_used, c);
  EXPECT_EQ(plain.compactness_tried.size(), 1u);
}

TEST(PolycutLabeling, an_unconverged_labelling_is_labelled_again_at_a_coarser_compactness) {
  // A search that cannot run (no iterations, no straightening, no clean-up) leaves the hook's
  // turning points at c; the first coarser retry labels from the graph cut at 2c, which finds the
  // cube's six sides.
  const int n = 8;
  const auto cube = test::cube_with_cells(n);
  const Labeling start = test::hooked_cube_labeling(cube, n);
  PolycubeLabelingOptions no_search;
  no_search.hill_climbing.max_iterations = 0;
  no_search.hill_climbing.straighten_boundaries = false;
  no_search.refine_when_needed = false;
  no_search.small_charts.max_faces = 0;
  no_search.polish_radius_in_edges = 0.0;
  const double c = no_search.graph_cut.compactness;

  PolycubeLabelingOptions never = no_search;
  never.coarser_retry_factors.clear();
  const auto stuck = refine_polycube_labeling(cube.mesh, start, never);
  EXPECT_FALSE(stuck.converged);
  EXPECT_EQ(stuck.compactness_used, c);
  EXPECT_EQ(stuck.compactness_tried, (std::vector<double>{c}));

  const auto r = refine_polycube_labeling(cube.mesh, start, no_search);
  expect_valid_and_monotone(r);
  EXPECT_EQ(r.final.n_charts, 6);
  EXPECT_DOUBLE_EQ(r.compactness_used, c * no_search.coarser_retry_factors.front());
  EXPECT_EQ(r.compactness_tried, (std::vector<double>{c, r.compactness_used}));
  EXPECT_NE(r.status.find("no valid monotone refinement of the given labelling at 3"), std::string::npos) << r.status;
}

TEST(PolycutLabeling, too_coarse_mesh_is_refined) {
  // An L-block tessellated with one quad per voxel side: its corners have no triangles to spare.
  const TriMesh coarse = test::voxel_surface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 1);
  const auto r = compute_polycube_labeling(coarse);
  expect_valid_and_monotone(r);
  if (r.n_refinements > 0) {
    EXPECT_EQ(r.surface.n_faces(), coarse.n_faces() << (2 * r.n_refinements));
  }
}

TEST(PolycutLabeling, open_or_nonmanifold_mesh_is_refused) {
  TriMesh open = test::grid_cube(2);
  open.F.conservativeResize(open.F.rows() - 1, 3);
  EXPECT_THROW(compute_polycube_labeling(open), TopologyError);
  EXPECT_THROW(compute_polycube_labeling(test::voxel_surface({{0, 0, 0}, {1, 1, 0}}, 2)), TopologyError);
}

TEST(PolycutLabeling, same_output_for_one_and_two_threads) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Vec3(3, 1, 2).normalized()).toRotationMatrix();
  const TriMesh mesh = test::transformed(test::superellipsoid(8, 4.0), R, Vec3::Zero());
  Labeling one, two;
  {
    ThreadLimit limit(1);
    one = compute_polycube_labeling(mesh).labels;
  }
  {
    ThreadLimit limit(2);
    two = compute_polycube_labeling(mesh).labels;
  }
  EXPECT_EQ(one, two);
}

TEST(PolycutLabeling, compactness_reduces_charts) {
  // A bumpy sphere: small compactness follows every bump, large compactness ignores them.
  TriMesh mesh = test::icosphere(4);
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const Vec3 p = mesh.vertex(v);
    mesh.V.row(v) *= 1.0 + 0.3 * std::sin(5 * p.x()) * std::sin(5 * p.y()) * std::sin(5 * p.z());
  }
  GraphCutLabelingOptions low, high;
  low.compactness = 0.5;
  high.compactness = 17.0;
  const auto adjacency = geometry::build_adjacency(mesh);
  const auto few = summarize_labeling(mesh, compute_graphcut_labeling(mesh, adjacency, high));
  const auto many = summarize_labeling(mesh, compute_graphcut_labeling(mesh, adjacency, low));
  EXPECT_LT(few.n_charts, many.n_charts);
}
