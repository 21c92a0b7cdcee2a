// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/geometry/subdivision.h"

#include <gtest/gtest.h>

#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/geometry/topology_report.h"
#include "support/shapes.h"

using namespace polyskel;

TEST(Subdivision, keeps_geometry_and_topology) {
  const TriMesh torus = test::torus(2.0, 0.5, 16, 8);
  const TriMesh fine = geometry::subdivide_midpoint(torus);
  EXPECT_EQ(fine.n_faces(), 4 * torus.n_faces());
  const auto report = geometry::compute_topology_report(fine);
  EXPECT_TRUE(report.is_closed_manifold());
  EXPECT_EQ(report.genus, 1);
  // Midpoint splits keep every triangle's plane: same area, same volume.
  EXPECT_NEAR(geometry::face_areas(fine).sum(), geometry::face_areas(torus).sum(), 1e-12);
  EXPECT_NEAR(geometry::signed_volume(fine), geometry::signed_volume(torus), 1e-12);
  EXPECT_EQ(fine.V.topRows(torus.n_vertices()), torus.V);
}
