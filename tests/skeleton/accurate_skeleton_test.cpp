// SPDX-License-Identifier: GPL-3.0-or-later
// The accurate perceptual skeleton (thesis §5.2): back-projection, rectified sequences, and
// centredness and topology on a generated torus.

#include <gtest/gtest.h>

#include "polyskel/core/error.h"
#include "polyskel/skeleton/accurate_skeleton.h"
#include "polyskel/skeleton/perceptual_skeleton.h"
#include "skeleton/tube_axes.h"

namespace polyskel::skeleton {
namespace {

TEST(AccurateSkeleton, RaysIntersectAtTheirCommonPoint) {
  const Vec3 x(0.3, -1.2, 2.0);
  std::vector<Vec3> o, d;
  for (int k = 0; k < 5; ++k) {
    const Vec3 dir = Vec3(std::cos(0.3 * k), 0.2 * k, std::sin(0.3 * k)).normalized();
    d.push_back(dir);
    o.push_back(x - (1.0 + k) * dir);
  }
  EXPECT_LT((intersect_rays(o, d) - x).norm(), 1e-9);
  EXPECT_THROW(intersect_rays({o[0]}, {d[0]}), InvalidInputError);
}

TEST(AccurateSkeleton, RotationSequenceIsRectified) {
  const auto cams = rotation_sequence(Vec3(0, 0, 1), Vec3::Zero(), 0.01, 256, 3.0, 60);
  ASSERT_EQ(cams.size(), 60U);
  const Vec3 p(0.4, -0.3, 0.7);
  const double row = cams[0].project(p).y();
  for (const auto& c : cams) EXPECT_NEAR(c.project(p).y(), row, 1e-9);
  EXPECT_NEAR(cams[1].view_direction().dot(cams[0].view_direction()), std::cos(3.0 * M_PI / 180.0), 1e-12);
}

TEST(AccurateSkeleton, TorusAxisIsCentredWithOneLoop) {
  const auto tubes = test::axis_tubes();
  const test::AxisTube& torus = tubes[0];
  ASSERT_EQ(torus.name, "torus");
  const TriMesh m = test::axis_tube_mesh(torus, false);  // ~3K faces
  AccurateSkeletonOptions o;
  o.resolution = 256;
  const AccurateSkeletonResult r = compute_accurate_skeleton(m, o);
  const SkeletonStats st = compute_stats(r.graph);
  EXPECT_EQ(st.loops, 1);
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.leaves, 0);
  EXPECT_EQ(st.joints, 0);
  const double diag = test::bbox_diagonal(m);
  double mean = 0.0, worst = 0.0;
  for (int i = 0; i < r.graph.n_nodes(); ++i) {
    const double d = test::distance_to_axis(torus, r.graph.node(i), 1000);
    mean += d;
    worst = std::max(worst, d);
    EXPECT_NEAR(r.graph.radius(i), 0.3, 0.05);  // §5.2.4 thickness
  }
  mean /= r.graph.n_nodes();
  EXPECT_LT(mean / diag, 0.002);  // issue 5: mean <= 0.2% of the diagonal
  EXPECT_LT(worst / diag, 0.01);  // max <= 1%
  EXPECT_GT(r.stats.cloud_points, 100);
  EXPECT_GT(r.stats.views, 0);
  EXPECT_LE(r.stats.views, 3 * 60);
}

TEST(AccurateSkeleton, MaximalBallsGiveOneSpherePerNode) {
  SkeletonGraph g;
  g.nodes = Eigen::MatrixX3d::Zero(2, 3);
  g.nodes(1, 0) = 1.0;
  g.radius = Eigen::Vector2d(0.5, 0.25);
  g.edges = {{0, 1}};
  const TriMesh balls = maximal_balls(g, 1);
  ASSERT_EQ(balls.n_faces(), 2 * 80);
  for (int v = 0; v < balls.n_vertices(); ++v) {
    const double r0 = (balls.vertex(v) - g.node(0)).norm(), r1 = (balls.vertex(v) - g.node(1)).norm();
    EXPECT_TRUE(std::abs(r0 - 0.5) < 1e-9 || std::abs(r1 - 0.25) < 1e-9);
  }
}

TEST(AccurateSkeleton, RejectsPointCloudsAndBadOptions) {
  TriMesh cloud;
  cloud.V = Eigen::MatrixX3d::Random(20, 3);
  EXPECT_THROW(compute_accurate_skeleton(cloud), InvalidInputError);
  AccurateSkeletonOptions o;
  o.step_deg = 0.0;
  EXPECT_THROW(o.validate(), InvalidInputError);
  EXPECT_EQ(parse_skeleton_method("accurate"), SkeletonMethod::Accurate);
}

}  // namespace
}  // namespace polyskel::skeleton
