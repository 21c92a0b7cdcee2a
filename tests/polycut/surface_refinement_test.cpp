// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/surface_refinement.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "polycut/volume_test_support.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polycut/detail/self_intersection.h"
#include "polyskel/polycut/polycube_volume.h"

namespace polyskel::polycut {
namespace {

double longest_edge(const TriMesh& mesh) {
  double longest = 0.0;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (mesh.vertex(mesh.F(f, k)) - mesh.vertex(mesh.F(f, (k + 1) % 3))).norm());
  return longest;
}

/// Barycentric coordinates of p in triangle f of `mesh` (p assumed in its plane).
Vec3 barycentric(const TriMesh& mesh, int f, const Vec3& p) {
  const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
  const Vec3 n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  const double u = (c - b).cross(p - b).dot(n) / area2, v = (a - c).cross(p - c).dot(n) / area2;
  return {u, v, 1.0 - u - v};
}

/// A coarse 1 x 1 x 2 box: 20 triangles, each chart carried by 2 or 4 of them.
struct CoarseBox {
  TriMesh mesh = test::rotated_and_perturbed(test::voxel_surface({{0, 0, 0}, {1, 0, 0}}, 1), 5.0, 0.0);
  Labeling labels = test::closest_axis_labeling(mesh);
};

TEST(SurfaceRefinement, splits_every_long_edge_and_keeps_the_geometry_and_labels) {
  const CoarseBox box;
  TriMesh surface = box.mesh;
  Labeling labels = box.labels;
  const double limit = 0.3;
  const int n_split = split_long_edges(surface, labels, limit);
  EXPECT_GT(n_split, 0);
  EXPECT_LE(longest_edge(surface), limit);
  // Closed and manifold: every edge has two faces; Euler characteristic 2; each split adds 2 faces.
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(surface);
  for (int e = 0; e < adjacency.n_edges(); ++e) EXPECT_EQ(adjacency.edge_faces.row_size(e), 2);
  EXPECT_EQ(surface.n_vertices() - adjacency.n_edges() + surface.n_faces(), 2);
  EXPECT_EQ(surface.n_faces(), box.mesh.n_faces() + 2 * n_split);
  // Same geometry: input vertices unchanged and first, same area and volume, every new triangle
  // inside an input triangle carrying the same label (the first n faces keep their index).
  EXPECT_TRUE((surface.V.topRows(box.mesh.n_vertices()).array() == box.mesh.V.array()).all());
  EXPECT_NEAR(geometry::face_areas(surface).sum(), geometry::face_areas(box.mesh).sum(), 1e-12);
  EXPECT_NEAR(geometry::signed_volume(surface), geometry::signed_volume(box.mesh), 1e-12);
  const Eigen::MatrixX3d normals = geometry::face_normals(surface), input_normals = geometry::face_normals(box.mesh);
  const Eigen::MatrixX3d centroids = geometry::face_centroids(surface);
  for (int f = 0; f < surface.n_faces(); ++f) {
    int parent = -1;
    for (int g = 0; g < box.mesh.n_faces() && parent < 0; ++g) {
      const Vec3 w = barycentric(box.mesh, g, centroids.row(f).transpose());
      const double off_plane = std::abs((centroids.row(f) - box.mesh.V.row(box.mesh.F(g, 0))).dot(input_normals.row(g)));
      if (w.minCoeff() > -1e-9 && off_plane < 1e-12) parent = g;
    }
    ASSERT_GE(parent, 0) << "triangle " << f << " lies in no input triangle";
    EXPECT_EQ(labels(f), box.labels(parent));
    EXPECT_GT(normals.row(f).dot(input_normals.row(parent)), 1.0 - 1e-12);  // same orientation
  }
}

double smallest_angle_deg(const TriMesh& mesh) {
  double smallest = 180.0;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 o = mesh.vertex(mesh.F(f, k));
      const Vec3 u = (mesh.vertex(mesh.F(f, (k + 1) % 3)) - o).normalized();
      const Vec3 v = (mesh.vertex(mesh.F(f, (k + 2) % 3)) - o).normalized();
      smallest = std::min(smallest, std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * 180.0 / 3.14159265358979323846);
    }
  return smallest;
}

TEST(SurfaceRefinement, longest_edge_bisection_keeps_the_angles_bounded) {
  // An edge is split only when it is the longest of both its triangles (Rivara): the smallest
  // angle never falls below half of the input's.
  const CoarseBox box;
  TriMesh surface = box.mesh;
  Labeling labels = box.labels;
  split_long_edges(surface, labels, 0.07);
  EXPECT_GE(smallest_angle_deg(surface), 0.5 * smallest_angle_deg(box.mesh) - 1e-9);
}

/// The split surface's midpoints are off their (rotated) input edges by round-off, so thousands of
/// nearly coplanar triangles meet: the exact orientation predicate finds no crossing among them
/// (a floating-point one did, and the split was dropped), and still finds a real one.
TEST(SurfaceRefinement, split_surface_is_not_read_as_self_intersecting) {
  const CoarseBox box;
  TriMesh surface = box.mesh;
  Labeling labels = box.labels;
  split_long_edges(surface, labels, 0.05);
  EXPECT_FALSE(detail::find_self_intersection(surface).has_value());
  TriMesh crossing;
  crossing.V.resize(6, 3);
  crossing.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, -0.5, 0.3, 0.2, 0.5, 0.2, 0.3, 0.5;
  crossing.F.resize(2, 3);
  crossing.F << 0, 1, 2, 3, 4, 5;
  EXPECT_TRUE(detail::find_self_intersection(crossing).has_value());
}

TEST(SurfaceRefinement, hex_size_comes_from_the_volume_and_the_hex_count) {
  const CoarseBox box;  // volume 2
  PolycubeQuantizationOptions quantization;
  quantization.target_hex_count = 2000;
  EXPECT_NEAR(estimate_hex_size(box.mesh, quantization), 0.1, 1e-12);  // (2 / 2000)^(1/3)
  quantization.hex_size = 0.25;
  EXPECT_EQ(estimate_hex_size(box.mesh, quantization), 0.25);
  TriMesh surface = box.mesh;
  Labeling labels = box.labels;
  SurfaceRefinementOptions refinement;
  refinement.max_edge_in_hexes = 2.0;
  const SurfaceRefinementStats stats = refine_surface_for_hex_size(surface, labels, quantization, refinement);
  EXPECT_EQ(stats.max_edge_length, 0.5);
  EXPECT_LE(longest_edge(surface), 0.5);
  refinement.max_edge_in_hexes = 0.0;  // off
  TriMesh unrefined = box.mesh;
  Labeling unrefined_labels = box.labels;
  EXPECT_EQ(refine_surface_for_hex_size(unrefined, unrefined_labels, quantization, refinement).n_split_edges, 0);
  EXPECT_EQ(unrefined.n_faces(), box.mesh.n_faces());
}

TEST(SurfaceRefinement, coarse_box_gets_a_clean_hex_mesh_on_its_own_geometry) {
  const CoarseBox box;
  PolycubeVolumeOptions options;
  options.quantization.target_hex_count = 1000;
  options.surface_refinement.max_edge_in_hexes = 1.0;
  const PolycubeVolumeResult result = run_polycube_volume(box.mesh, box.labels, options);
  EXPECT_GT(result.surface_refinement.n_split_edges, 0);
  EXPECT_LE(longest_edge(result.surface), result.surface_refinement.max_edge_length);
  EXPECT_EQ(result.n_flipped_faces, 0);
  EXPECT_EQ(result.n_inverted_tets, 0);
  EXPECT_LE(result.planarity_residual_rel, 1e-9);
  ASSERT_TRUE(result.has_hex);
  EXPECT_EQ(result.hex_quality.n_inverted, 0);
  // The hex boundary against the ORIGINAL 12 triangles: a box's hexes fill it exactly.
  const HausdorffDistance to_input = hausdorff_distance(box.mesh, result.hex.hexes.V, result.hex.boundary_quads);
  EXPECT_LE(to_input.symmetric(), 1e-3 * result.input_diagonal);
}

}  // namespace
}  // namespace polyskel::polycut
