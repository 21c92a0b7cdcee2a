// SPDX-License-Identifier: GPL-3.0-or-later
// The accurate perceptual skeleton (thesis §5.2): back-projection, rectified sequences, and
// centredness and topology on a generated torus.

#include <gtest/gtest.h>

#include <limits>

#include "polyskel/core/error.h"
#include "polyskel/skeleton/accurate_skeleton.h"
#include "polyskel/skeleton/perceptual_skeleton.h"
#include "polyskel/render/rasterizer.h"
#include "polyskel/geometry/topology_report.h"
#include "skeleton/detail/accurate_slices.h"
#include "skeleton/detail/mesh_genus.h"
#include "skeleton/detail/solid_probe.h"
#include "skeleton/tube_axes.h"
#include "support/shapes.h"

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

TEST(AccurateSkeleton, RowSlicesSeeWhatTheRasterizerSees) {
  // The cross-sections of a rotation sequence give the crossings of every pixel's ray: on a
  // closed mesh an even number, and the rasterizer's depth lists except at a few pixel
  // centres on an edge (the rasterizer snaps vertices to 1/256 pixel, which also moves the
  // depth of faces seen at a grazing angle).
  const auto tubes = test::axis_tubes();
  const TriMesh m = test::axis_tube_mesh(tubes[1], false);  // trefoil, ~3K faces
  const auto cams = rotation_sequence(Vec3(0.3, 0.2, 1.0).normalized(), Vec3(0.05, -0.02, 0.0), 0.06, 128, 30.0, 6);
  const detail::RowSlices slices(m, cams[0]);
  EXPECT_GT(slices.segment_count(), 1000U);
  for (const auto& cam : cams) {
    const auto layers = render::render_depth_layers(m, cam);
    const detail::RowSlices::Crossings crossings = slices.crossings(cam);
    const detail::RowSlices::View view = slices.render(cam, 0.0);
    ASSERT_EQ(crossings.start.size(), layers.size() + 1);
    int covered = 0, differ = 0, odd = 0;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const int n = crossings.start[i + 1] - crossings.start[i];
      covered += n > 0 ? 1 : 0;
      odd += n % 2;
      EXPECT_EQ(view.coverage.pixels[i], n > 0 ? 1 : 0);
      EXPECT_EQ(view.sheets.pixels[i], n);  // merge 0: every crossing is a sheet
      if (n != static_cast<int>(layers[i].size())) {
        ++differ;
        continue;
      }
      for (int k = 0; k < n; ++k)
        EXPECT_NEAR(crossings.depth[static_cast<std::size_t>(crossings.start[i] + k)], layers[i][static_cast<std::size_t>(k)], 0.5 * cam.pixel_size);
    }
    EXPECT_GT(covered, 1000);
    EXPECT_EQ(odd, 0);
    EXPECT_LE(differ, covered / 200);
  }
  // Sheets merged: the two walls of a strand seen across (0.7 = 12 pixels apart) are one.
  const detail::RowSlices::View merged = slices.render(cams[0], 12.0);
  const detail::RowSlices::Crossings all = slices.crossings(cams[0]);
  int fewer = 0;
  for (std::size_t i = 0; i < merged.sheets.pixels.size(); ++i) {
    const int n = all.start[i + 1] - all.start[i];
    EXPECT_EQ(merged.sheets.pixels[i] > 0, n > 0);
    EXPECT_LE(merged.sheets.pixels[i], n);
    fewer += merged.sheets.pixels[i] < n ? 1 : 0;
  }
  EXPECT_GT(fewer, 1000);
  // Another sequence's camera does not see these sections.
  const auto other = rotation_sequence(Vec3(1, 0, 0), Vec3::Zero(), 0.06, 128, 30.0, 1);
  EXPECT_THROW(static_cast<void>(slices.render(other[0], 0.0)), InvalidInputError);
}

TEST(AccurateSkeleton, SolidProbeTellsTheInsideOfATorus) {
  const auto tubes = test::axis_tubes();
  const TriMesh m = test::axis_tube_mesh(tubes[0], false);  // torus: axis radius 1, tube 0.3
  const detail::SolidProbe probe(m, Eigen::Matrix3d::Identity(), 128);
  for (int k = 0; k < 12; ++k) {
    const double a = k * M_PI / 6.0;
    EXPECT_TRUE(probe.inside(Vec3(std::cos(a), std::sin(a), 0.0)));         // on the axis
    EXPECT_TRUE(probe.inside(Vec3(1.2 * std::cos(a), 1.2 * std::sin(a), 0.1)));
    EXPECT_FALSE(probe.inside(Vec3(0.5 * std::cos(a), 0.5 * std::sin(a), 0.0)));  // the hole
    EXPECT_FALSE(probe.inside(Vec3(std::cos(a), std::sin(a), 0.5)));      // above the tube
  }
  EXPECT_GT(probe.inside_fraction(Vec3(0.9, 0.0, 0.0), Vec3(1.1, 0.0, 0.0)), 0.99);
  const double across = probe.inside_fraction(Vec3(-1.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0));  // through the hole
  EXPECT_GT(across, 0.2);
  EXPECT_LT(across, 0.4);
}

// A cloud along the axis of a torus (radius 1, thickness 0.3) with a 40 degree hole, as
// occlusions leave it; `inside` says whether segments stay in the tube.
struct RingCloud {
  Eigen::MatrixX3d points;
  Eigen::VectorXd radius;
};
RingCloud ring_with_gap() {
  const int n = 320;
  RingCloud c;
  c.points.resize(n, 3);
  c.radius = Eigen::VectorXd::Constant(n, 0.3);
  for (int i = 0; i < n; ++i) {
    const double a = (20.0 + 320.0 * i / (n - 1)) * M_PI / 180.0;
    c.points.row(i) << std::cos(a), std::sin(a), 0.0;
  }
  return c;
}
double fraction_in_tube(const Vec3& a, const Vec3& b) {
  int in = 0;
  const int n = 50;
  for (int k = 0; k <= n; ++k) {
    const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
    const double rho = std::hypot(p.x(), p.y());
    in += std::hypot(rho - 1.0, p.z()) < 0.3 ? 1 : 0;
  }
  return static_cast<double>(in) / (n + 1);
}

TEST(AccurateSkeleton, HolesInTheCloudCloseALoopOnlyWhenTheGenusAllowsIt) {
  const RingCloud c = ring_with_gap();
  AccurateSkeletonOptions o;
  ShapeConstraints shape;
  shape.inside_fraction = fraction_in_tube;
  shape.max_loops = 1;
  AccurateSkeletonStats stats;
  SkeletonStats st = compute_stats(curves_from_cloud(c.points, c.radius, 0.01, o, &stats, shape));
  EXPECT_EQ(st.loops, 1);
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.leaves, 0);
  shape.max_loops = 0;  // a genus-0 shape: the ends stay apart
  st = compute_stats(curves_from_cloud(c.points, c.radius, 0.01, o, &stats, shape));
  EXPECT_EQ(st.loops, 0);
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.leaves, 2);
}

// Two collinear branches of 100 points each along x, over [-2.6, -0.6] and [0.6, 2.6].
Eigen::MatrixX3d collinear_branches_with_gap() {
  const int n = 100;
  Eigen::MatrixX3d P(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    P.row(i) << -0.6 - 2.0 * i / (n - 1), 0.0, 0.0;
    P.row(n + i) << 0.6 + 2.0 * i / (n - 1), 0.0, 0.0;
  }
  return P;
}

TEST(AccurateSkeleton, CurvesAcrossHolesStayInsideTheShape) {
  // Two collinear branches whose facing ends are 1.2 apart (4 thicknesses): one tube with a
  // hidden stretch, or two parts; only the shape test tells.
  const Eigen::MatrixX3d P = collinear_branches_with_gap();
  const int n = static_cast<int>(P.rows()) / 2;
  const Eigen::VectorXd R = Eigen::VectorXd::Constant(2 * n, 0.3);
  AccurateSkeletonOptions o;
  ShapeConstraints one_tube;
  one_tube.inside_fraction = [](const Vec3&, const Vec3&) { return 1.0; };
  one_tube.max_loops = 0;
  EXPECT_EQ(compute_stats(curves_from_cloud(P, R, 0.01, o, nullptr, one_tube)).components, 1);
  ShapeConstraints two_parts;
  two_parts.inside_fraction = [](const Vec3& a, const Vec3& b) {
    return (std::abs(a.x()) > 0.5 && std::abs(b.x()) > 0.5 && a.x() * b.x() > 0) ? 1.0 : 0.0;
  };
  EXPECT_EQ(compute_stats(curves_from_cloud(P, R, 0.01, o, nullptr, two_parts)).components, 2);
}

TEST(AccurateSkeleton, GapsJoinLeavesOfAlikeThickness) {
  // Two collinear branches whose facing ends are 1.2 apart. Both 0.3 thick (4 thicknesses
  // apart): one tube with a hidden stretch, closed by a gap curve. A thin piece (0.05) facing
  // the thick branch: 1.2 is 8.9 x the geometric mean (0.12), no hidden stretch of one tube
  // (a horse's ear facing its neck); the pieces are still joined, but not by a gap curve.
  const Eigen::MatrixX3d P = collinear_branches_with_gap();
  const int n = static_cast<int>(P.rows()) / 2;
  Eigen::VectorXd R = Eigen::VectorXd::Constant(2 * n, 0.3);
  AccurateSkeletonOptions o;
  ShapeConstraints shape;
  shape.inside_fraction = [](const Vec3&, const Vec3&) { return 1.0; };
  shape.max_loops = 0;
  AccurateSkeletonStats stats;
  EXPECT_EQ(compute_stats(curves_from_cloud(P, R, 0.01, o, &stats, shape)).components, 1);
  EXPECT_EQ(stats.gaps_closed, 1);
  R.tail(n).setConstant(0.05);
  EXPECT_EQ(compute_stats(curves_from_cloud(P, R, 0.01, o, &stats, shape)).components, 1);
  EXPECT_EQ(stats.gaps_closed, 0);
}

TEST(AccurateSkeleton, LeavesAreJoinedOnlyToBranchesCloseAhead) {
  // Two parallel branches 1.5 apart (5 thicknesses), the upper one starting at x = 3: its
  // leaf points along the lower branch, whose nearest node within 60 degrees ahead is 1.73
  // away (5.8 thicknesses). Farther than join_length (4): not joined there; the pieces are
  // bridged where they run side by side (x >= 3). With join_length 8 the join runs diagonally
  // ahead of the leaf (the noisy horse's hind leg joined the chest that way, through the body).
  const int n = 200;
  Eigen::MatrixX3d P(n + n / 2, 3);
  for (int i = 0; i < n; ++i) P.row(i) << 6.0 * i / (n - 1), 0.0, 0.0;
  for (int i = 0; i < n / 2; ++i) P.row(n + i) << 3.0 + 3.0 * i / (n / 2 - 1), 1.5, 0.0;
  const Eigen::VectorXd R = Eigen::VectorXd::Constant(P.rows(), 0.3);
  ShapeConstraints shape;
  shape.inside_fraction = [](const Vec3&, const Vec3&) { return 1.0; };
  shape.max_loops = 0;
  const auto leftmost_between = [&](const AccurateSkeletonOptions& o) {
    AccurateSkeletonStats stats;
    const SkeletonGraph g = curves_from_cloud(P, R, 0.01, o, &stats, shape);
    EXPECT_EQ(compute_stats(g).components, 1);
    double x = std::numeric_limits<double>::infinity();
    for (int i = 0; i < g.n_nodes(); ++i)
      if (g.node(i).y() > 0.2 && g.node(i).y() < 1.3) x = std::min(x, g.node(i).x());
    return x;
  };
  AccurateSkeletonOptions o;
  EXPECT_GT(leftmost_between(o), 2.9);
  o.join_length = 8.0;
  EXPECT_LT(leftmost_between(o), 2.8);
}

TEST(AccurateSkeleton, GapCurvesAreCentredInTheShape) {
  // A straight tube (radius 0.3 about the x axis) whose cloud has a hole at |x| < 0.6 and
  // branch ends that bend up by 0.15 towards it: the cubic across the hole follows the bend;
  // with the solid known its points move to the tube's axis.
  const int n = 120;
  Eigen::MatrixX3d P(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const double x = 0.6 + 2.0 * i / (n - 1), bend = x < 1.0 ? 0.15 * std::pow(1.0 - (x - 0.6) / 0.4, 2) : 0.0;
    P.row(i) << -x, bend, 0.0;
    P.row(n + i) << x, bend, 0.0;
  }
  const Eigen::VectorXd R = Eigen::VectorXd::Constant(2 * n, 0.3);
  AccurateSkeletonOptions o;
  ShapeConstraints tube;
  tube.inside = [](const Vec3& p) { return std::hypot(p.y(), p.z()) < 0.3 && std::abs(p.x()) < 3.0; };
  tube.inside_fraction = [&tube](const Vec3& a, const Vec3& b) { return tube.inside(a) && tube.inside(b) ? 1.0 : 0.0; };
  tube.max_loops = 0;
  const auto off_axis_in_gap = [&](const ShapeConstraints& shape) {
    AccurateSkeletonStats stats;
    const SkeletonGraph g = curves_from_cloud(P, R, 0.01, o, &stats, shape);
    EXPECT_EQ(stats.gaps_closed, 1);
    EXPECT_EQ(compute_stats(g).components, 1);
    double worst = 0.0;
    for (int i = 0; i < g.n_nodes(); ++i)
      if (std::abs(g.node(i).x()) < 0.3) worst = std::max(worst, std::hypot(g.node(i).y(), g.node(i).z()));
    return worst;
  };
  ShapeConstraints no_centring = tube;
  no_centring.inside = nullptr;
  EXPECT_GT(off_axis_in_gap(no_centring), 0.1);
  EXPECT_LT(off_axis_in_gap(tube), 0.03);
}

TEST(AccurateSkeleton, LoopCapIsTheGenusOfClosedManifoldsOnly) {
  // The loop cap: the topology report's genus on closed manifold meshes, -1 otherwise.
  const auto report_genus = [](const TriMesh& m) {
    const geometry::TopologyReport t = geometry::compute_topology_report(m);
    return t.closed && t.edge_manifold && t.vertex_manifold ? t.genus : -1;
  };
  const auto tubes = test::axis_tubes();
  std::vector<TriMesh> meshes{test::axis_tube_mesh(tubes[0], false), test::axis_tube_mesh(tubes[1], false),
                              test::axis_tube_mesh(tubes[2], false), test::icosphere(2),
                              test::merged({test::torus(2.0, 0.5, 24, 12),
                                            test::transformed(test::torus(2.0, 0.5, 20, 10), Eigen::Matrix3d::Identity(), Vec3(9, 0, 0)),
                                            test::transformed(test::icosphere(1), Eigen::Matrix3d::Identity(), Vec3(0, 9, 0))})};
  EXPECT_EQ(detail::closed_manifold_genus(meshes[0]), 1);
  EXPECT_EQ(detail::closed_manifold_genus(meshes[2]), 0);
  EXPECT_EQ(detail::closed_manifold_genus(meshes[4]), 2);
  // Open: one face removed.
  TriMesh open = meshes[3];
  open.F.conservativeResize(open.F.rows() - 1, 3);
  meshes.push_back(open);
  EXPECT_EQ(detail::closed_manifold_genus(open), -1);
  // Pinched: two spheres sharing one vertex.
  const TriMesh a = test::icosphere(1);
  TriMesh pinched = test::merged({a, test::transformed(a, Eigen::Matrix3d::Identity(), Vec3(2, 0, 0))});
  const Vec3 touch = a.vertex(0);
  int far = 0;  // the second sphere's vertex nearest the first's vertex 0, moved onto it and welded
  for (int v = a.n_vertices(); v < pinched.n_vertices(); ++v)
    if ((pinched.vertex(v) - touch).norm() < (pinched.vertex(far) - touch).norm() || far < a.n_vertices()) far = v;
  for (int f = 0; f < pinched.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (pinched.F(f, k) == far) pinched.F(f, k) = 0;
  meshes.push_back(pinched);
  EXPECT_EQ(detail::closed_manifold_genus(pinched), -1);
  // Non-manifold edge: a third face on an edge of the sphere.
  TriMesh fin = meshes[3];
  fin.V.conservativeResize(fin.V.rows() + 1, 3);
  fin.V.row(fin.V.rows() - 1) << 5, 5, 5;
  fin.F.conservativeResize(fin.F.rows() + 1, 3);
  fin.F.row(fin.F.rows() - 1) << fin.F(0, 0), fin.F(0, 1), static_cast<int>(fin.V.rows() - 1);
  meshes.push_back(fin);
  EXPECT_EQ(detail::closed_manifold_genus(fin), -1);
  for (const TriMesh& m : meshes) EXPECT_EQ(detail::closed_manifold_genus(m), report_genus(m));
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
