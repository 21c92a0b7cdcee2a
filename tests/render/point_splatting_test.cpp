// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/point_splatting.h"

#include <gtest/gtest.h>

#include <cmath>

#include "polyskel/core/error.h"
#include "polyskel/render/rasterizer.h"
#include "support/shapes.h"

namespace polyskel::render {
namespace {

// Fibonacci sphere: the even sampling of a scan.
Eigen::MatrixX3d sphere_samples(int n, double radius) {
  Eigen::MatrixX3d P(n, 3);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, rho = std::sqrt(1.0 - z * z);
    P.row(i) << radius * rho * std::cos(golden * i), radius * rho * std::sin(golden * i), radius * z;
  }
  return P;
}

TEST(PointSplatting, spacing_of_a_regular_grid) {
  Eigen::MatrixX3d P(400, 3);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) P.row(20 * i + j) << 0.1 * i, 0.1 * j, 0.0;
  EXPECT_NEAR(estimate_point_spacing(P), 0.1, 1e-9);
  EXPECT_THROW(estimate_point_spacing(P.topRows(1)), InvalidInputError);
}

TEST(PointSplatting, closed_point_silhouette_matches_the_mesh_silhouette) {
  const Eigen::MatrixX3d P = sphere_samples(3000, 1.0);
  const OrthoCamera cam = look_along(Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3::Zero(), 2.4 / 200, 200, 200);
  const MaskImage points = render_point_silhouette(P, cam);
  const MaskImage mesh = render_silhouette(test::icosphere(4), cam);
  int differ = 0;
  for (std::size_t i = 0; i < mesh.pixels.size(); ++i) differ += points.pixels[i] != mesh.pixels[i] ? 1 : 0;
  const double area = static_cast<double>(count_nonzero(mesh));
  // Only a rim about one sample spacing wide may differ; no holes inside.
  EXPECT_LT(differ, 0.08 * area);
  for (int y = 60; y < 140; ++y)
    for (int x = 60; x < 140; ++x) EXPECT_EQ(points(x, y), 1);
}

TEST(PointSplatting, options_are_validated) {
  PointSilhouetteOptions o;
  o.closing_radius_factor = -1.0;
  EXPECT_THROW(o.validate(), InvalidInputError);
  o = {};
  o.spacing = 0.0;
  EXPECT_THROW(o.validate(), InvalidInputError);
}

}  // namespace
}  // namespace polyskel::render
