// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/topology_report.h"

#include <gtest/gtest.h>

#include "support/shapes.h"

using namespace polyskel;

TEST(TopologyReport, sphere_is_closed_genus_zero) {
  const auto r = geometry::compute_topology_report(test::icosphere(2));
  EXPECT_TRUE(r.is_closed_manifold());
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.n_components, 1);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_GT(r.signed_volume, 0.0);
}

TEST(TopologyReport, torus_has_genus_one) {
  const auto r = geometry::compute_topology_report(test::torus(2.0, 0.5, 24, 12));
  EXPECT_TRUE(r.is_closed_manifold());
  EXPECT_EQ(r.genus, 1);
  EXPECT_GT(r.signed_volume, 0.0);
}

TEST(TopologyReport, voxel_ring_has_genus_one) {
  std::vector<std::array<int, 3>> ring;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      if (x != 1 || y != 1) ring.push_back({x, y, 0});
  const auto r = geometry::compute_topology_report(test::voxel_surface(ring, 2));
  EXPECT_TRUE(r.is_closed_manifold());
  EXPECT_EQ(r.genus, 1);
}

TEST(TopologyReport, two_components_and_open_mesh) {
  const TriMesh two = test::merged({test::icosphere(1), test::transformed(test::icosphere(1),
                                   Eigen::Matrix3d::Identity(), Vec3(5, 0, 0))});
  EXPECT_EQ(geometry::compute_topology_report(two).n_components, 2);
  TriMesh open = test::grid_cube(2);
  open.F.conservativeResize(open.F.rows() - 1, 3);
  const auto r = geometry::compute_topology_report(open);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.n_border_edges, 3);
  EXPECT_NE(r.first_defect().find("open"), std::string::npos);
}

TEST(TopologyReport, flipped_face_breaks_orientation) {
  TriMesh mesh = test::grid_cube(2);
  std::swap(mesh.F(0, 1), mesh.F(0, 2));
  const auto r = geometry::compute_topology_report(mesh);
  EXPECT_FALSE(r.oriented);
  EXPECT_EQ(r.n_inconsistent_edges, 3);
}

TEST(TopologyReport, nonmanifold_edge_and_duplicate_vertices) {
  // Two cubes sharing one edge: voxels touching only along an edge.
  const auto r = geometry::compute_topology_report(test::voxel_surface({{0, 0, 0}, {1, 1, 0}}, 1));
  EXPECT_FALSE(r.edge_manifold);
  TriMesh dup = test::grid_cube(1);
  dup.V.conservativeResize(dup.V.rows() + 1, 3);
  dup.V.row(dup.V.rows() - 1) = dup.V.row(0);
  const auto d = geometry::compute_topology_report(dup);
  EXPECT_EQ(d.n_duplicate_vertices, 1);
  EXPECT_EQ(d.n_isolated_vertices, 1);
}
