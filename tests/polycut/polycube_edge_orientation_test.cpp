// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_edge_orientation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "polycut/labeling_test_support.h"
#include "polycut/volume_test_support.h"
#include "polyskel/polycut/chart_analysis.h"

namespace polyskel::polycut {
namespace {

/// Per plane, a coordinate read on geometry V (any vertex of the plane: V is nearly a PolyCube).
Eigen::VectorXd plane_coordinates_on(const std::vector<PolycubeEdge>& edges, const Eigen::MatrixX3d& V) {
  int n_planes = 0;
  for (const PolycubeEdge& e : edges) n_planes = std::max({n_planes, e.first_plane + 1, e.last_plane + 1});
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n_planes);
  for (const PolycubeEdge& e : edges) {
    z(e.first_plane) = V(e.vertices.front(), e.axis);
    z(e.last_plane) = V(e.vertices.back(), e.axis);
  }
  return z;
}

std::vector<int> signs_on(const std::vector<PolycubeEdge>& edges, const Eigen::MatrixX3d& V) {
  std::vector<int> sign;
  for (const PolycubeEdge& e : edges)
    sign.push_back(V(e.vertices.back(), e.axis) > V(e.vertices.front(), e.axis) ? 1 : -1);
  return sign;
}

void expect_embedded_turnings(const PolycubeEdgeOrientation& o) {
  for (size_t c = 0; c < o.face_turning.size(); ++c) EXPECT_EQ(o.face_turning[c], o.face_expected_turning[c]) << "chart " << c;
  EXPECT_EQ(o.n_bad_faces, 0);
  EXPECT_EQ(o.n_bad_corners, 0);
}

TEST(PolycubeEdgeOrientation, keeps_the_orientation_of_a_polycube_like_input) {
  for (const test::VolumeTestShape& shape : test::volume_test_shapes()) {
    SCOPED_TRACE(shape.name);
    const Labeling labeling = test::closest_axis_labeling(shape.mesh);
    const std::vector<PolycubeEdge> edges = polycube_edges(shape.mesh, labeling);
    ASSERT_FALSE(edges.empty());
    const PolycubeEdgeOrientation o = orient_polycube_edges(shape.mesh, labeling, edges, signs_on(edges, shape.mesh.V),
                                                            plane_coordinates_on(edges, shape.mesh.V));
    expect_embedded_turnings(o);
    EXPECT_EQ(o.n_bad_faces_before, 0);
    EXPECT_EQ(o.n_pairs_flipped, 0);
    EXPECT_EQ(o.sign, signs_on(edges, shape.mesh.V));
    for (const auto& [turning, expected] : polycube_face_turnings(shape.mesh, labeling, shape.mesh.V))
      EXPECT_EQ(turning, expected);
  }
}

// A folded soft solution reads one PolyCube edge backwards on both of its charts (and its planes
// come out swapped): the faces around it turn by the wrong amount, the repair reverses that pair.
TEST(PolycubeEdgeOrientation, repairs_a_mirrored_plane_pair) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[1];  // L-block: a reflex edge
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const std::vector<PolycubeEdge> edges = polycube_edges(shape.mesh, labeling);
  const std::vector<int> truth = signs_on(edges, shape.mesh.V);
  // Every plane pair in turn: its edges' preferences reversed, its planes swapped.
  std::vector<std::pair<int, int>> pairs;
  for (const PolycubeEdge& e : edges) pairs.push_back(std::minmax(e.first_plane, e.last_plane));
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [p, q] : pairs) {
    SCOPED_TRACE(testing::Message() << "planes " << p << ", " << q);
    std::vector<int> preferred = truth;
    for (size_t e = 0; e < edges.size(); ++e)
      if (std::pair<int, int>(std::minmax(edges[e].first_plane, edges[e].last_plane)) == std::pair{p, q})
        preferred[e] = -preferred[e];
    Eigen::VectorXd z = plane_coordinates_on(edges, shape.mesh.V);
    std::swap(z(p), z(q));
    const PolycubeEdgeOrientation o = orient_polycube_edges(shape.mesh, labeling, edges, preferred, z);
    EXPECT_GT(o.n_bad_faces_before, 0);
    expect_embedded_turnings(o);
    EXPECT_EQ(o.sign, truth);
  }
}

// Every preference reversed and every plane swapped: the greedy flips may stop short of an
// embedded orientation, the exact search may not (one exists: the shape is a PolyCube).
TEST(PolycubeEdgeOrientation, finds_an_embedded_orientation_from_any_preference) {
  for (const test::VolumeTestShape& shape : test::volume_test_shapes()) {
    SCOPED_TRACE(shape.name);
    const Labeling labeling = test::closest_axis_labeling(shape.mesh);
    const std::vector<PolycubeEdge> edges = polycube_edges(shape.mesh, labeling);
    std::vector<int> preferred = signs_on(edges, shape.mesh.V);
    for (size_t e = 0; e < preferred.size(); e += 2) preferred[e] = -preferred[e];
    const Eigen::VectorXd z = -plane_coordinates_on(edges, shape.mesh.V);
    const PolycubeEdgeOrientation o = orient_polycube_edges(shape.mesh, labeling, edges, preferred, z);
    expect_embedded_turnings(o);
    EXPECT_FALSE(o.proven_unrealisable);
  }
}

TEST(PolycubeEdgeOrientation, polycube_like_labellings_are_realisable) {
  for (const test::VolumeTestShape& shape : test::volume_test_shapes()) {
    SCOPED_TRACE(shape.name);
    const PolycubeRealisability r = polycube_realisability(shape.mesh, test::closest_axis_labeling(shape.mesh));
    EXPECT_TRUE(r.realisable);
    EXPECT_FALSE(r.unknown);
    EXPECT_EQ(r.n_bad_faces, 0);
  }
}

TEST(PolycubeEdgeOrientation, swapped_cube_sides_are_unrealisable_at_their_corners) {
  const test::CubeCells cube = test::cube_with_cells(6);
  const Labeling labels = test::swapped_x_sides_cube_labeling(cube);
  const ChartAnalysis analysis = analyze_charts(cube.mesh, geometry::build_adjacency(cube.mesh), labels);
  ASSERT_TRUE(analysis.valid());
  ASSERT_TRUE(zero_length_boundaries(analysis).empty());
  const PolycubeRealisability r = polycube_realisability(cube.mesh, labels);
  EXPECT_FALSE(r.realisable);
  EXPECT_FALSE(r.unknown);
  EXPECT_GT(r.n_bad_faces + r.n_bad_corners, 0);
  ASSERT_FALSE(r.defect_sites.empty());
  for (int v : r.defect_sites)  // every site is one of the cube's eight corners
    EXPECT_TRUE(std::binary_search(analysis.corners.begin(), analysis.corners.end(), v)) << v;
}

}  // namespace
}  // namespace polyskel::polycut
