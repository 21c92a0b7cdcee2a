// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/small_chart_absorption.h"

#include <gtest/gtest.h>

#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/graphcut_labeling.h"
#include "polyskel/polycut/turning_points.h"
#include "support/shapes.h"

namespace polyskel::polycut {
namespace {

ChartAnalysis charts_of(const TriMesh& mesh, const Labeling& labels) {
  return analyze_charts(mesh, geometry::build_adjacency(mesh), labels);
}

int turning_points(const TriMesh& mesh, const ChartAnalysis& analysis) {
  int n = 0;
  for (const auto& m : analyze_monotonicity(mesh, analysis)) n += m.n_turning_points;
  return n;
}

TEST(SmallChartAbsorption, a_tiny_bump_goes_into_the_face_it_sits_on) {
  // A 12 x 12 slab with one voxel on it: the bump's cap and four sides are 2-triangle charts of
  // 0.3% of the area each. The cap cannot go alone (its opposite sides would meet); with the
  // sides it can.
  std::vector<std::array<int, 3>> voxels;
  for (int x = 0; x < 12; ++x)
    for (int y = 0; y < 12; ++y) voxels.push_back({x, y, 0});
  voxels.push_back({5, 6, 1});
  const TriMesh mesh = test::voxel_surface(voxels, 1);
  Labeling labels = compute_closest_axis_labeling(mesh);
  const ChartAnalysis before = charts_of(mesh, labels);
  ASSERT_TRUE(before.valid());
  ASSERT_EQ(before.n_charts(), 11);
  const SmallChartAbsorptionStats stats = absorb_small_charts(mesh, labels);
  EXPECT_EQ(stats.n_candidates, 5);
  EXPECT_EQ(stats.n_absorbed, 5);
  const ChartAnalysis after = charts_of(mesh, labels);
  EXPECT_TRUE(after.valid());
  EXPECT_EQ(after.n_charts(), 6);  // the slab's box
  EXPECT_LE(turning_points(mesh, after), turning_points(mesh, before));
}

TEST(SmallChartAbsorption, keeps_a_labelling_where_no_chart_can_go) {
  const TriMesh mesh = test::grid_cube(4);
  Labeling labels = compute_closest_axis_labeling(mesh);
  const Labeling original = labels;
  SmallChartAbsorptionOptions everything;
  everything.max_faces = 1000;  // every side is a candidate, none can go (opposite sides would meet)
  everything.max_area_fraction = 1.0;
  const SmallChartAbsorptionStats stats = absorb_small_charts(mesh, labels, everything);
  EXPECT_EQ(stats.n_candidates, 6);
  EXPECT_EQ(stats.n_absorbed, 0);
  EXPECT_TRUE(labels == original);
  SmallChartAbsorptionOptions off;
  off.enabled = false;
  EXPECT_EQ(absorb_small_charts(mesh, labels, off).n_absorbed, 0);
}

}  // namespace
}  // namespace polyskel::polycut
