// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/gaussian_curvature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "polyskel/geometry/mesh_measures.h"
#include "support/shapes.h"

namespace polyskel::registration {
namespace {

constexpr double kRoundOff = 1e-9;  // sums of a few thousand angles / areas

TEST(GaussianCurvature, angle_defects_satisfy_gauss_bonnet) {
  // Closed genus 0: total defect 4 pi; torus (genus 1): 0. Exact in the discrete setting.
  const auto sphere = compute_gaussian_curvature(test::icosphere(3, 2.0));
  EXPECT_NEAR(sphere.angle_defect.sum(), 4.0 * std::numbers::pi, kRoundOff);
  const auto ring = compute_gaussian_curvature(test::torus(1.0, 0.3, 40, 16));
  EXPECT_NEAR(ring.angle_defect.sum(), 0.0, kRoundOff);
}

TEST(GaussianCurvature, mixed_areas_partition_the_surface) {
  for (const TriMesh& mesh : {test::icosphere(2), test::torus(1.0, 0.2, 30, 8), test::capsule(0.3, 1.0, 12)}) {
    const auto measures = compute_gaussian_curvature(mesh);
    EXPECT_NEAR(measures.area.sum(), geometry::face_areas(mesh).sum(), kRoundOff);
    EXPECT_TRUE((measures.area.array() > 0.0).all());
  }
}

TEST(GaussianCurvature, sphere_curvature_is_one_over_radius_squared) {
  constexpr double kRadius = 2.0;
  constexpr double kDiscretisationError = 0.02;  // 2% at 1280 faces
  const auto measures = compute_gaussian_curvature(test::icosphere(3, kRadius));
  for (Eigen::Index v = 0; v < measures.curvature.size(); ++v)
    EXPECT_NEAR(measures.curvature(v) * kRadius * kRadius, 1.0, kDiscretisationError) << "vertex " << v;
}

TEST(GaussianCurvature, flat_and_border_vertices) {
  // Flat square grid (one side of a cube, made open): interior vertices have zero defect,
  // border vertices use pi (a straight border edge has zero geodesic curvature).
  TriMesh cube = test::grid_cube(4);
  TriMesh side;
  side.V = cube.V;
  std::vector<int> kept;
  for (int f = 0; f < cube.n_faces(); ++f)
    if (std::abs(cube.V(cube.F(f, 0), 2)) < 1e-12 && std::abs(cube.V(cube.F(f, 1), 2)) < 1e-12 &&
        std::abs(cube.V(cube.F(f, 2), 2)) < 1e-12)
      kept.push_back(f);
  side.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) side.F.row(static_cast<Eigen::Index>(i)) = cube.F.row(kept[i]);
  ASSERT_EQ(side.n_faces(), 32);
  const auto measures = compute_gaussian_curvature(side);
  for (int v = 0; v < side.n_vertices(); ++v) {
    if (std::abs(side.V(v, 2)) > 1e-12) continue;  // not on this side
    const double x = side.V(v, 0), y = side.V(v, 1);
    const bool corner = (x == 0.0 || x == 1.0) && (y == 0.0 || y == 1.0);
    // Corners of the square turn by pi/2; every other vertex is flat.
    EXPECT_NEAR(measures.angle_defect(v), corner ? 0.5 * std::numbers::pi : 0.0, kRoundOff) << x << " " << y;
  }
}

TEST(GaussianCurvature, invariant_under_rigid_motion) {
  const TriMesh mesh = test::torus(1.0, 0.4, 24, 12);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const auto a = compute_gaussian_curvature(mesh);
  const auto b = compute_gaussian_curvature(test::transformed(mesh, R, Vec3(5, -3, 2)));
  EXPECT_LT((a.curvature - b.curvature).cwiseAbs().maxCoeff(), 1e-9 * a.curvature.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace polyskel::registration
