// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_volume.h"

#include <gtest/gtest.h>

#include "polyskel/core/parallel.h"
#include "polycut/volume_test_support.h"

namespace polyskel::polycut {
namespace {

TEST(PolycubeVolume, l_block_pipeline_gives_an_exact_polycube_and_a_valid_map) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[1];
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  const PolycubeVolumeResult result = run_polycube_volume(shape.mesh, labeling);
  EXPECT_EQ(result.n_charts, 8);   // an L-block has 8 faces
  EXPECT_EQ(result.n_corners, 12); // and 12 corners
  EXPECT_EQ(result.n_polycube_edges, 18);
  EXPECT_LE(result.planarity_residual_rel, 1e-9);
  EXPECT_EQ(result.n_inverted_tets, 0);
  EXPECT_EQ(result.n_flipped_faces, 0);
  EXPECT_EQ(result.polycube.F, shape.mesh.F);  // same connectivity: the vertex correspondence is the map
  EXPECT_EQ(result.polycube_tets.T, result.tets.T);
  EXPECT_EQ(result.times.size(), 6u);  // tets, positioning, map, quantisation, hexes, hex metrics
}

TEST(PolycubeVolume, same_result_with_one_and_two_threads) {
  const test::VolumeTestShape shape = test::volume_test_shapes()[4];
  const Labeling labeling = test::closest_axis_labeling(shape.mesh);
  Eigen::MatrixX3d one, two;
  {
    ThreadLimit limit(1);
    one = run_polycube_volume(shape.mesh, labeling).polycube_tets.V;
  }
  {
    ThreadLimit limit(2);
    two = run_polycube_volume(shape.mesh, labeling).polycube_tets.V;
  }
  EXPECT_TRUE((one.array() == two.array()).all());
}

}  // namespace
}  // namespace polyskel::polycut
