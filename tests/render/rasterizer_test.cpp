// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/rasterizer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "polyskel/core/error.h"
#include "polyskel/core/parallel.h"
#include "polyskel/render/camera.h"
#include "support/shapes.h"

namespace polyskel::render {
namespace {

OrthoCamera camera_z(double pixel_size, int n) {
  return look_along(Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3::Zero(), pixel_size, n, n);
}

TEST(Camera, project_unproject_round_trip) {
  const OrthoCamera c = look_along(Vec3(1, 2, -3), Vec3(0, 0, 1), Vec3(0.5, 0, 1), 0.01, 300, 200);
  const Vec3 p(0.3, -0.2, 0.7);
  const Eigen::Vector2d uv = c.project(p);
  EXPECT_LT((c.unproject(uv.x(), uv.y(), c.depth(p)) - p).norm(), 1e-12);
  EXPECT_NEAR(c.right().dot(c.up()), 0.0, 1e-12);
  EXPECT_NEAR(c.view_direction().dot(Vec3(1, 2, -3).normalized()), 1.0, 1e-12);
}

TEST(Camera, bad_arguments_throw) {
  EXPECT_THROW(look_along(Vec3::Zero(), Vec3(0, 1, 0), Vec3::Zero(), 1.0, 10, 10), InvalidInputError);
  EXPECT_THROW(look_along(Vec3(0, 0, 1), Vec3(0, 1, 0), Vec3::Zero(), 0.0, 10, 10), InvalidInputError);
  EXPECT_THROW(look_along(Vec3(0, 0, 1), Vec3(0, 1, 0), Vec3::Zero(), 1.0, 0, 10), InvalidInputError);
  EXPECT_NO_THROW(look_along(Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3::Zero(), 1.0, 10, 10));  // fallback up
}

TEST(Rasterizer, sphere_silhouette_area_and_layers) {
  constexpr double kRadius = 1.0;
  constexpr int kN = 256;
  const TriMesh sphere = test::icosphere(5, kRadius);
  const OrthoCamera cam = camera_z(2.4 / kN, kN);
  const RasterBuffers b = rasterize(sphere, cam, {true, true, true});
  const double area_px = M_PI * kRadius * kRadius / (cam.pixel_size * cam.pixel_size);
  const double covered = static_cast<double>(count_nonzero(b.coverage));
  // The inscribed polyhedron loses a thin rim; boundary pixels flip either way.
  EXPECT_NEAR(covered, area_px, 0.01 * area_px);
  int bad_phi = 0;
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) {
      const int phi = b.layers(x, y);
      if ((phi != 0) != (b.coverage(x, y) != 0)) ++bad_phi;
      if (phi != 0 && phi != 2) ++bad_phi;  // a convex closed surface: front and back
    }
  EXPECT_EQ(bad_phi, 0);
  // Depth at the image centre is the front pole (depth -1 with the camera centre at the origin).
  EXPECT_NEAR(b.depth(kN / 2, kN / 2), -kRadius, 2e-3);
  EXPECT_GE(b.face(kN / 2, kN / 2), 0);
}

// Number of crossings of the ray {x = x0, z = z0} along y with the torus (R, r) about Z.
int torus_crossings(double R, double r, double x0, double z0) {
  if (std::abs(z0) >= r) return 0;
  const double h = std::sqrt(r * r - z0 * z0);  // |rho - R| < h
  const double outer = R + h, inner = R - h;
  if (std::abs(x0) >= outer) return 0;
  return std::abs(x0) < inner ? 4 : 2;
}

TEST(Rasterizer, torus_layer_count_matches_analytic_side_view) {
  constexpr double R = 1.0, r = 0.35;
  constexpr int kN = 200;
  const TriMesh torus = test::torus(R, r, 256, 96);
  const OrthoCamera cam = look_along(Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3::Zero(), 3.0 / kN, kN, kN);
  const LayerImage phi = render_layer_count(torus, cam);
  int agree = 0, total = 0;
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) {
      const Vec3 p = cam.unproject(x + 0.5, y + 0.5, 0.0);
      const int expected = torus_crossings(R, r, p.x(), p.z());
      ++total;
      agree += phi(x, y) == expected ? 1 : 0;
    }
  // Only pixels within a facet's sagitta of the analytic boundaries may differ.
  EXPECT_GT(static_cast<double>(agree) / total, 0.985);
  // Top view: an annulus with Phi = 2.
  const OrthoCamera top = camera_z(3.0 / kN, kN);
  const LayerImage phi_top = render_layer_count(torus, top);
  for (int y = 0; y < kN; y += 7)
    for (int x = 0; x < kN; x += 7) {
      const Vec3 p = top.unproject(x + 0.5, y + 0.5, 0.0);
      const double rho = std::hypot(p.x(), p.y());
      if (std::abs(rho - R) < r - 0.03) {
        EXPECT_EQ(phi_top(x, y), 2);
      }
      if (std::abs(rho - R) > r + 0.01) {
        EXPECT_EQ(phi_top(x, y), 0);
      }
    }
}

TEST(Rasterizer, closed_mesh_layers_are_even) {
  const TriMesh mesh = test::transformed(test::torus(1.0, 0.4, 64, 32),
                                         Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()).toRotationMatrix(),
                                         Vec3(0.1, 0, 0));
  const LayerImage phi = render_layer_count(mesh, camera_z(3.2 / 160, 160));
  for (const auto v : phi.pixels) EXPECT_EQ(v % 2, 0);
}

TEST(Rasterizer, silhouette_of_one_orientation_is_exact_on_closed_meshes) {
  // Coarse triangles, many pixel centres on shared edges and vertices (snapped to a 1/8 px lattice).
  TriMesh torus = test::transformed(test::torus(1.0, 0.4, 24, 12),
                                    Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()).toRotationMatrix(),
                                    Vec3(0.1, 0, 0));
  const OrthoCamera cam = camera_z(3.2 / 160, 160);
  for (int v = 0; v < torus.n_vertices(); ++v)
    for (int c = 0; c < 2; ++c) torus.V(v, c) = std::round(torus.V(v, c) / cam.pixel_size * 8) * cam.pixel_size / 8;
  const MaskImage all = render_silhouette(torus, cam);
  EXPECT_EQ(render_silhouette(torus, cam, true).pixels, all.pixels);
  EXPECT_EQ(all.pixels, rasterize(torus, cam).coverage.pixels);
  TriMesh flipped = torus;
  flipped.F.col(1).swap(flipped.F.col(2));
  EXPECT_EQ(render_silhouette(flipped, cam, true).pixels, all.pixels);
}

TEST(Rasterizer, soup_and_open_mesh_render_like_the_mesh) {
  const TriMesh sphere = test::icosphere(3);
  TriMesh soup;
  soup.V.resize(3 * sphere.n_faces(), 3);
  soup.F.resize(sphere.n_faces(), 3);
  for (int f = 0; f < sphere.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) = sphere.V.row(sphere.F(f, k));
      soup.F(f, k) = 3 * f + (2 - k);  // flipped orientation too
    }
  const OrthoCamera cam = camera_z(2.4 / 128, 128);
  EXPECT_EQ(render_silhouette(sphere, cam).pixels, render_silhouette(soup, cam).pixels);
}

TEST(Rasterizer, same_output_with_one_and_two_threads) {
  const TriMesh mesh = test::torus(1.0, 0.3, 128, 48);
  const OrthoCamera cam = look_along(Vec3(0.3, 1, 0.2), Vec3(0, 0, 1), Vec3::Zero(), 3.0 / 300, 300, 300);
  RasterBuffers one, two;
  {
    ThreadLimit limit(1);
    one = rasterize(mesh, cam, {true, true, true});
  }
  {
    ThreadLimit limit(2);
    two = rasterize(mesh, cam, {true, true, true});
  }
  EXPECT_EQ(one.coverage.pixels, two.coverage.pixels);
  EXPECT_EQ(one.layers.pixels, two.layers.pixels);
  EXPECT_EQ(one.depth.pixels, two.depth.pixels);
  EXPECT_EQ(one.face.pixels, two.face.pixels);
}

TEST(Rasterizer, bad_face_index_throws) {
  TriMesh mesh = test::icosphere(1);
  mesh.F(0, 0) = mesh.n_vertices();
  EXPECT_THROW(render_silhouette(mesh, camera_z(0.01, 32)), InvalidInputError);
}

}  // namespace
}  // namespace polyskel::render
