// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/hex_smoothing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "polyskel/polycut/graphcut_labeling.h"
#include "polyskel/polycut/hex_quality.h"
#include "support/shapes.h"

namespace polyskel::polycut {
namespace {

/// An n x n x n grid of unit hexes (VTK order) and its boundary quads.
std::pair<HexMesh, QuadMatrix> hex_grid(int n) {
  HexMesh mesh;
  const int m = n + 1;
  auto index = [m](int i, int j, int k) { return (k * m + j) * m + i; };
  mesh.V.resize(m * m * m, 3);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) mesh.V.row(index(i, j, k)) << i, j, k;
  mesh.H.resize(n * n * n, 8);
  std::vector<std::array<int, 4>> quads;
  int h = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++h) {
        mesh.H.row(h) << index(i, j, k), index(i + 1, j, k), index(i + 1, j + 1, k), index(i, j + 1, k),
            index(i, j, k + 1), index(i + 1, j, k + 1), index(i + 1, j + 1, k + 1), index(i, j + 1, k + 1);
        if (k == 0) quads.push_back({index(i, j, 0), index(i, j + 1, 0), index(i + 1, j + 1, 0), index(i + 1, j, 0)});
        if (k == n - 1) quads.push_back({index(i, j, n), index(i + 1, j, n), index(i + 1, j + 1, n), index(i, j + 1, n)});
        if (j == 0) quads.push_back({index(i, 0, k), index(i + 1, 0, k), index(i + 1, 0, k + 1), index(i, 0, k + 1)});
        if (j == n - 1) quads.push_back({index(i, n, k), index(i, n, k + 1), index(i + 1, n, k + 1), index(i + 1, n, k)});
        if (i == 0) quads.push_back({index(0, j, k), index(0, j, k + 1), index(0, j + 1, k + 1), index(0, j + 1, k)});
        if (i == n - 1) quads.push_back({index(n, j, k), index(n, j + 1, k), index(n, j + 1, k + 1), index(n, j, k + 1)});
      }
  QuadMatrix Q(static_cast<Eigen::Index>(quads.size()), 4);
  for (size_t q = 0; q < quads.size(); ++q) Q.row(static_cast<Eigen::Index>(q)) << quads[q][0], quads[q][1], quads[q][2], quads[q][3];
  return {mesh, Q};
}

TEST(HexSmoothing, untangles_interior_vertices_and_keeps_the_boundary) {
  auto [mesh, quads] = hex_grid(4);
  const HexMesh original = mesh;
  // Push two interior vertices through their neighbours: several hexes invert.
  mesh.V.row((1 * 5 + 1) * 5 + 1) << 2.6, 2.4, 2.7;
  mesh.V.row((3 * 5 + 2) * 5 + 2) << 1.2, 1.5, 1.1;
  ASSERT_GT(scaled_jacobian_stats(hex_scaled_jacobians(mesh)).n_inverted, 0);
  HexSmoothingOptions whole_mesh;
  whole_mesh.quality_threshold = 1.0 + 1e-9;  // every hex is below: all interior vertices move
  const HexSmoothingStats stats = smooth_hex_mesh(mesh, quads, whole_mesh);
  EXPECT_GT(stats.n_inverted_corners_before, 0);
  EXPECT_EQ(stats.n_inverted_corners_after, 0);
  EXPECT_EQ(stats.n_free_vertices, 27);  // the 3 x 3 x 3 interior vertices
  const ScaledJacobianStats quality = scaled_jacobian_stats(hex_scaled_jacobians(mesh));
  EXPECT_EQ(quality.n_inverted, 0);
  EXPECT_GT(quality.min, 0.9);  // back to (almost) the regular grid
  for (Eigen::Index q = 0; q < quads.rows(); ++q)
    for (int c = 0; c < 4; ++c) EXPECT_TRUE(mesh.V.row(quads(q, c)) == original.V.row(quads(q, c)));
}

TEST(HexSmoothing, moves_only_vertices_near_poor_hexes) {
  auto [mesh, quads] = hex_grid(6);
  mesh.V.row((1 * 7 + 1) * 7 + 1) << 1.5, 1.4, 1.6;  // a poor but valid corner region
  const HexMesh before = mesh;
  HexSmoothingOptions options;
  options.rings = 1;
  smooth_hex_mesh(mesh, quads, options);
  EXPECT_TRUE(mesh.V.row((5 * 7 + 5) * 7 + 5) == before.V.row((5 * 7 + 5) * 7 + 5));  // far away: untouched
  EXPECT_FALSE(mesh.V.row((1 * 7 + 1) * 7 + 1) == before.V.row((1 * 7 + 1) * 7 + 1));
  EXPECT_GT(scaled_jacobian_stats(hex_scaled_jacobians(mesh)).min, scaled_jacobian_stats(hex_scaled_jacobians(before)).min);
}

TEST(HexSmoothing, disabled_leaves_the_mesh_alone) {
  auto [mesh, quads] = hex_grid(2);
  mesh.V.row((1 * 3 + 1) * 3 + 1) << 1.3, 0.8, 1.1;
  const HexMesh before = mesh;
  HexSmoothingOptions options;
  options.enabled = false;
  smooth_hex_mesh(mesh, quads, options);
  EXPECT_TRUE(mesh.V == before.V);
}

TEST(HexSmoothing, joint_patch_moves_never_lower_the_minimum) {
  // Neighbouring interior vertices sheared the same way: the patch pass may only add to what the
  // one-vertex search reaches.
  auto [mesh, quads] = hex_grid(5);
  for (int i = 1; i <= 3; ++i) mesh.V.row((2 * 6 + 2) * 6 + i) += Eigen::RowVector3d(0.35, 0.3, 0.25);
  HexMesh without = mesh;
  HexSmoothingOptions off;
  off.patch_rounds = 0;
  smooth_hex_mesh(without, quads, off);
  const HexSmoothingStats stats = smooth_hex_mesh(mesh, quads, HexSmoothingOptions{});
  const ScaledJacobianStats with_patches = scaled_jacobian_stats(hex_scaled_jacobians(mesh));
  EXPECT_EQ(with_patches.n_inverted, 0);
  EXPECT_GE(with_patches.min, scaled_jacobian_stats(hex_scaled_jacobians(without)).min);
  EXPECT_GE(stats.n_patch_moves, 0);
}

}  // namespace
}  // namespace polyskel::polycut

namespace polyskel::polycut {
namespace {

/// The surface of [0, n]^3 (8 x 8 quads per side), its closest-axis labelling, one chart per side.
struct BoxSupport {
  TriMesh surface;
  Labeling labels;
  Eigen::VectorXi charts;
};
BoxSupport box_support(int n) {
  BoxSupport box;
  box.surface = test::grid_cube(8);
  box.surface.V *= static_cast<double>(n);
  box.labels = compute_closest_axis_labeling(box.surface);
  box.charts = box.labels;  // a cube: one chart per label
  return box;
}

double distance_to_box_surface(const Eigen::RowVector3d& p, double n) {
  double inside = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) inside = std::min({inside, std::abs(p(a)), std::abs(n - p(a))});
  return inside;
}

TEST(HexSmoothing, boundary_vertices_slide_on_the_input_and_creases_keep_their_vertices) {
  constexpr int n = 4;
  auto [mesh, quads] = hex_grid(n);
  const Eigen::MatrixX3d grid = mesh.V;
  // A face vertex pushed within its side, an edge vertex along its (creased) cube edge.
  const int face_vertex = (0 * 5 + 2) * 5 + 2, edge_vertex = (0 * 5 + 0) * 5 + 2;
  mesh.V.row(face_vertex) << 2.7, 2.45, 0.0;
  mesh.V.row(edge_vertex) << 2.6, 0.0, 0.0;
  HexMesh fixed = mesh;
  HexSmoothingOptions whole_mesh;
  whole_mesh.quality_threshold = 1.0 + 1e-9;
  smooth_hex_mesh(fixed, quads, whole_mesh);
  const BoxSupport box = box_support(n);
  const HexBoundarySupport support{box.surface, box.labels, box.charts, grid};
  const HexMesh before = mesh;
  const HexSmoothingStats stats = smooth_hex_mesh(mesh, quads, support, whole_mesh);
  EXPECT_GT(stats.n_sliding_vertices, 0);
  for (Eigen::Index q = 0; q < quads.rows(); ++q)
    for (int c = 0; c < 4; ++c) {
      const int v = quads(q, c);
      EXPECT_LE(distance_to_box_surface(mesh.V.row(v), n), 1e-9);
      int on_planes_before = 0, on_planes_after = 0;  // 2: on a cube edge, 3: a corner
      for (int a = 0; a < 3; ++a) {
        on_planes_before += grid(v, a) == 0.0 || grid(v, a) == n ? 1 : 0;
        on_planes_after += std::abs(mesh.V(v, a)) <= 1e-9 || std::abs(mesh.V(v, a) - n) <= 1e-9 ? 1 : 0;
      }
      EXPECT_GE(on_planes_after, on_planes_before);
      if (on_planes_before == 3) {
        EXPECT_TRUE(mesh.V.row(v) == before.V.row(v));
      }
    }
  EXPECT_FALSE(mesh.V.row(face_vertex) == before.V.row(face_vertex));
  EXPECT_FALSE(mesh.V.row(edge_vertex) == before.V.row(edge_vertex));
  const double sliding_min = scaled_jacobian_stats(hex_scaled_jacobians(mesh)).min;
  EXPECT_GT(sliding_min, scaled_jacobian_stats(hex_scaled_jacobians(fixed)).min);
  EXPECT_GT(sliding_min, scaled_jacobian_stats(hex_scaled_jacobians(before)).min);
}

TEST(HexSmoothing, sliding_is_deterministic_and_can_be_turned_off) {
  constexpr int n = 3;
  auto [mesh, quads] = hex_grid(n);
  const Eigen::MatrixX3d grid = mesh.V;
  mesh.V.row((0 * 4 + 1) * 4 + 1) << 1.5, 1.4, 0.0;
  const BoxSupport box = box_support(n);
  const HexBoundarySupport support{box.surface, box.labels, box.charts, grid};
  HexMesh a = mesh, b = mesh, off = mesh;
  smooth_hex_mesh(a, quads, support);
  smooth_hex_mesh(b, quads, support);
  EXPECT_TRUE(a.V == b.V);
  HexSmoothingOptions no_sliding;
  no_sliding.slide_boundary = false;
  smooth_hex_mesh(off, quads, support, no_sliding);
  for (Eigen::Index q = 0; q < quads.rows(); ++q)
    for (int c = 0; c < 4; ++c) EXPECT_TRUE(off.V.row(quads(q, c)) == mesh.V.row(quads(q, c)));
}

}  // namespace
}  // namespace polyskel::polycut

namespace polyskel::polycut {
namespace {

/// Fidelity pass: the box of [0, 4]^3 with a bump of height 0.25 on its top side (inside the +Z
/// chart, between hex vertices): the flat hex quad under it cuts it off; a boundary vertex moves
/// towards its apex, the hex boundary gets closer to the input and every vertex stays on it.
TEST(HexSmoothing, boundary_moves_towards_a_tip_the_quads_cut) {
  constexpr int n = 4;
  auto [mesh, quads] = hex_grid(n);
  const Eigen::MatrixX3d grid = mesh.V;
  BoxSupport box = box_support(n);
  int apex = -1;
  for (int v = 0; v < box.surface.n_vertices(); ++v)
    if ((box.surface.V.row(v) - Eigen::RowVector3d(1.5, 1.5, 4.0)).norm() < 1e-12) apex = v;
  ASSERT_GE(apex, 0);
  box.surface.V(apex, 2) += 0.25;  // labels and charts stay those of the box
  // One poor hex elsewhere (an interior vertex pushed, no smoothing to fix it): the pass may
  // then lower other hexes to the worst-hex threshold, not below.
  mesh.V.row((1 * 5 + 3) * 5 + 3) << 2.7, 2.7, 1.3;
  HexSmoothingOptions options;
  options.quality_threshold = 0.0;  // no energy smoothing: the fidelity pass alone
  options.worst_hex_sweeps = 0;
  const HexBoundarySupport support{box.surface, box.labels, box.charts, grid};
  const HexMesh before = mesh;
  const HexSmoothingStats stats = smooth_hex_mesh(mesh, quads, support, options);
  EXPECT_GT(stats.n_fidelity_moves, 0);
  const double before_distance = hausdorff_distance(box.surface, before.V, quads).symmetric();
  const double after_distance = hausdorff_distance(box.surface, mesh.V, quads).symmetric();
  EXPECT_LT(after_distance, before_distance);
  const ScaledJacobianStats quality_before = scaled_jacobian_stats(hex_scaled_jacobians(before));
  const ScaledJacobianStats quality_after = scaled_jacobian_stats(hex_scaled_jacobians(mesh));
  EXPECT_GE(quality_after.min, quality_before.min);
  EXPECT_EQ(quality_after.n_inverted, 0);
  const HausdorffDistance on_input = hausdorff_distance(box.surface, mesh.V, quads);
  EXPECT_LE(on_input.boundary_vertices_to_surface, 1e-9);
  HexMesh off = before;
  options.fidelity_tolerance = 0.0;  // off: nothing moves
  smooth_hex_mesh(off, quads, support, options);
  EXPECT_TRUE(off.V == before.V);
}

}  // namespace
}  // namespace polyskel::polycut
