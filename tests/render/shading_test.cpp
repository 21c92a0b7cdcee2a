// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/shading.h"

#include <gtest/gtest.h>

#include "polyskel/core/error.h"
#include "polyskel/core/parallel.h"
#include "support/shapes.h"

namespace polyskel::render {
namespace {

constexpr Rgb8 kWhite = {255, 255, 255};

OrthoCamera front_camera(int n, double half_extent) {
  return look_along(Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3::Zero(), 2.0 * half_extent / n, n, n);
}

MeshLayer layer(const TriMesh& mesh, Rgb8 color, double opacity = 1.0) {
  MeshLayer l;
  l.mesh = mesh;
  l.color = color;
  l.opacity = opacity;
  return l;
}

// Hue test: is `c` a shade of pure `base` (one channel dominant as in base)?
bool dominant(Rgb8 c, int channel) {
  const auto k = static_cast<std::size_t>(channel);
  return c[k] > 2 * c[(k + 1) % 3] + 10 && c[k] > 2 * c[(k + 2) % 3] + 10;
}

TEST(Shading, empty_pixels_are_background_and_front_faces_lit) {
  const TriMesh sphere = test::icosphere(3, 0.5);
  Scene scene;
  scene.meshes.push_back(layer(sphere, {220, 30, 30}));
  const RgbImage image = render_scene(scene, front_camera(64, 1.0));
  EXPECT_EQ(image(1, 1), kWhite);
  EXPECT_TRUE(dominant(image(32, 32), 0));
  // The light comes from the upper left: the lower-right flank is darker than the centre.
  EXPECT_GT(image(30, 30)[0], image(32 + 10, 32 + 10)[0]);
}

TEST(Shading, nearer_opaque_mesh_hides_farther_one) {
  const TriMesh near_sphere = test::transformed(test::icosphere(3, 0.4), Eigen::Matrix3d::Identity(), Vec3(0, 0, 1));
  const TriMesh far_sphere = test::icosphere(3, 0.8);
  Scene scene;
  scene.meshes.push_back(layer(near_sphere, {30, 30, 220}));
  scene.meshes.push_back(layer(far_sphere, {220, 30, 30}));
  const RgbImage image = render_scene(scene, front_camera(64, 1.0));
  EXPECT_TRUE(dominant(image(32, 32), 2));          // blue in front
  EXPECT_TRUE(dominant(image(32, 32 + 20), 0));     // red around it
}

TEST(Shading, translucent_mesh_blends_over_what_is_behind) {
  const TriMesh inner = test::icosphere(3, 0.3);
  const TriMesh outer = test::icosphere(3, 0.9);
  Scene opaque;
  opaque.meshes.push_back(layer(inner, {30, 30, 220}));
  Scene both = opaque;
  both.meshes.push_back(layer(outer, {220, 220, 220}, 0.3));
  const OrthoCamera cam = front_camera(64, 1.0);
  const RgbImage a = render_scene(opaque, cam), b = render_scene(both, cam);
  EXPECT_TRUE(dominant(b(32, 32), 2));  // the inner sphere still shows through
  EXPECT_NE(a(32, 32), b(32, 32));      // but tinted by the outer one
  EXPECT_NE(b(32, 32 + 22), kWhite);    // the outer shell covers the background
}

TEST(Shading, skeleton_nodes_and_edges_are_drawn) {
  Scene scene;
  SkeletonLayer s;
  s.nodes.resize(2, 3);
  s.nodes << -0.5, 0, 0, 0.5, 0, 0;
  s.radius = Eigen::Vector2d(0.1, 0.2);
  s.edges = {{0, 1}};
  s.node_scale = 0.3;
  scene.skeletons.push_back(s);
  const RgbImage image = render_scene(scene, front_camera(100, 1.0));
  EXPECT_NE(image(50, 50), kWhite);         // edge in the middle
  EXPECT_NE(image(75, 50), kWhite);         // node 1
  EXPECT_EQ(image(50, 10), kWhite);
  // The node of radius 0.2 (x 0.3 = 0.06 = 3 px) is larger than the other one.
  int big = 0, small = 0;
  for (int y = 40; y < 60; ++y) {
    big += image(75, y) != kWhite;
    small += image(25, y) != kWhite;
  }
  EXPECT_GT(big, small);
}

TEST(Shading, coincident_poses_are_marked) {
  const TriMesh sphere = test::icosphere(3, 0.5);
  Scene scene;
  scene.meshes.push_back(layer(sphere, {220, 30, 30}));
  scene.meshes.push_back(layer(sphere, {30, 30, 220}));
  scene.coincident_tolerance = 0.01;
  const RgbImage image = render_scene(scene, front_camera(64, 1.0));
  const Rgb8 c = image(32, 32);
  EXPECT_FALSE(dominant(c, 0));
  EXPECT_FALSE(dominant(c, 2));
  EXPECT_LT(std::abs(int{c[0]} - int{c[2]}), 12);  // grey
}

TEST(Shading, independent_of_thread_count) {
  Scene scene;
  scene.meshes.push_back(layer(test::torus(0.6, 0.25, 48, 24), {200, 120, 40}));
  const OrthoCamera cam = view_camera("iso", scene_points(scene), 96, 96);
  ShadingOptions options;
  options.supersampling = 2;
  RgbImage one;
  {
    ThreadLimit limit(1);
    one = render_scene(scene, cam, options);
  }
  EXPECT_EQ(render_scene(scene, cam, options).pixels, one.pixels);
}

TEST(Shading, views_fit_the_scene) {
  const TriMesh box = test::transformed(test::grid_cube(2), Eigen::Vector3d(3, 1, 0.5).asDiagonal(), Vec3(5, 5, 5));
  Scene scene;
  scene.meshes.push_back(layer(box, {200, 200, 200}));
  for (const auto& view : view_names()) {
    const RgbImage image = render_scene(scene, view_camera(view, scene_points(scene), 80, 80));
    int covered = 0, border = 0;
    for (int y = 0; y < 80; ++y)
      for (int x = 0; x < 80; ++x) {
        const bool c = image(x, y) != kWhite;
        covered += c;
        if (c && (x < 2 || y < 2 || x > 77 || y > 77)) ++border;
      }
    EXPECT_GT(covered, 400) << view;  // something substantial in sight
    EXPECT_EQ(border, 0) << view;     // inside the 5% margin
  }
  EXPECT_THROW(view_camera("diagonal", scene_points(scene), 8, 8), InvalidInputError);
}

TEST(Shading, bad_inputs_throw) {
  Scene scene;
  MeshLayer l = layer(test::icosphere(1), {1, 2, 3});
  l.face_colors.resize(3);
  scene.meshes.push_back(l);
  EXPECT_THROW(render_scene(scene, front_camera(8, 1.0)), InvalidInputError);
  ShadingOptions bad;
  bad.supersampling = 9;
  EXPECT_THROW(render_scene(Scene{}, front_camera(8, 1.0), bad), InvalidInputError);
}

}  // namespace
}  // namespace polyskel::render
