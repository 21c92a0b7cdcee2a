// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/result_picture.h"

#include <gtest/gtest.h>

#include "polyskel/core/error.h"
#include "polyskel/polycut/labeling.h"
#include "polyskel/render/text_overlay.h"
#include "support/shapes.h"

namespace polyskel::render {
namespace {

int count_color(const RgbImage& image, Rgb8 c, int tolerance) {
  int n = 0;
  for (const auto& p : image.pixels)
    if (std::abs(p[0] - c[0]) <= tolerance && std::abs(p[1] - c[1]) <= tolerance && std::abs(p[2] - c[2]) <= tolerance)
      ++n;
  return n;
}

Eigen::VectorXi closest_axis_labels(const TriMesh& m) {
  Eigen::VectorXi labels(m.n_faces());
  for (int f = 0; f < m.n_faces(); ++f) {
    const Vec3 n = (m.vertex(m.F(f, 1)) - m.vertex(m.F(f, 0))).cross(m.vertex(m.F(f, 2)) - m.vertex(m.F(f, 0)));
    Eigen::Index a = 0;
    n.cwiseAbs().maxCoeff(&a);
    labels(f) = 2 * static_cast<int>(a) + (n(a) < 0 ? 1 : 0);
  }
  return labels;
}

PictureOptions small(bool grid = false) {
  PictureOptions o;
  o.size = 256;
  o.supersampling = 1;
  o.grid = grid;
  o.view = "iso";
  return o;
}

TEST(ResultPicture, labelling_shows_the_visible_label_colours_and_legend) {
  const TriMesh cube = test::grid_cube(3);
  PictureContent content;
  content.surfaces.push_back({"cube", cube, closest_axis_labels(cube), false});
  const RgbImage image = render_picture(content, small());
  // The legend swatches are exact label colours; lit faces are shades of them. All six
  // labels are listed, so each colour appears exactly at least in its swatch.
  for (int l = 0; l < polycut::kNumLabels; ++l) {
    const auto c = polycut::label_color(l);
    EXPECT_GT(count_color(image, {c[0], c[1], c[2]}, 0), 20) << polycut::label_name(l);
  }
}

TEST(ResultPicture, polycube_axis_colours_equal_the_labelling) {
  const TriMesh cube = test::grid_cube(2);
  PictureContent a, b;
  a.surfaces.push_back({"cube", cube, closest_axis_labels(cube), false});
  b.surfaces.push_back({"cube", cube, std::nullopt, true});
  const Scene sa = picture_scene(a), sb = picture_scene(b);
  EXPECT_EQ(sa.meshes[0].face_colors, sb.meshes[0].face_colors);
  EXPECT_EQ(sb.meshes[0].name, "polycube");
}

TEST(ResultPicture, hex_mesh_is_coloured_by_scaled_jacobian) {
  HexMesh hex;
  hex.V.resize(8, 3);
  hex.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  hex.H.resize(1, 8);
  hex.H << 0, 1, 2, 3, 4, 5, 6, 7;
  PictureContent content;
  content.volume = PictureContent::Volume{"cube.mesh", hex_boundary(hex), hex_scaled_jacobians(hex)};
  const Scene scene = picture_scene(content);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].name, "hex mesh");
  for (const auto& c : scene.meshes[0].face_colors) EXPECT_EQ(c, quality_color(1.0));
  EXPECT_GT(count_color(render_picture(content, small()), quality_color(1.0), 0), 0);
  EXPECT_EQ(quality_color(-0.5), quality_color(0.0));
}

TEST(ResultPicture, two_poses_overlay_with_skeleton_and_grid) {
  const TriMesh a = test::capsule(0.3, 1.0, 24);
  const TriMesh b = test::transformed(a, Eigen::Matrix3d::Identity(), Vec3(0.0, 0.2, 0.0));
  PictureContent content;
  content.surfaces.push_back({"a", a, std::nullopt, false});
  content.surfaces.push_back({"b", b, std::nullopt, false});
  const Scene scene = picture_scene(content);
  ASSERT_TRUE(scene.coincident_tolerance.has_value());
  EXPECT_EQ(scene.meshes[0].name, "pose 1");
  const RgbImage grid = render_picture(content, small(true));
  EXPECT_EQ(grid.width, 256);
  // Each pose's colour shows where the other is not.
  EXPECT_GT(count_color(grid, {235, 135, 45}, 60), 50);
  EXPECT_GT(count_color(grid, {70, 125, 215}, 60), 50);

  SkeletonLayer s;
  s.nodes.resize(2, 3);
  s.nodes << -1, 0, 0, 1, 0, 0;
  s.edges = {{0, 1}};
  content.surfaces.pop_back();
  content.skeleton = s;
  const Scene with_skeleton = picture_scene(content);
  EXPECT_LT(with_skeleton.meshes[0].opacity, 1.0);
  EXPECT_EQ(with_skeleton.skeletons.size(), 1u);
}

TEST(ResultPicture, bad_requests_throw) {
  EXPECT_THROW(render_picture(PictureContent{}, small()), InvalidInputError);
  PictureContent content;
  content.surfaces.push_back({"cube", test::grid_cube(1), Eigen::VectorXi::Zero(3), false});
  EXPECT_THROW(render_picture(content, small()), InvalidInputError);
  PictureOptions bad = small();
  bad.view = "sideways";
  EXPECT_THROW(bad.validate(), InvalidInputError);
}

TEST(TextOverlay, text_is_drawn_inside_its_box) {
  RgbImage image(100, 30, {255, 255, 255});
  draw_text(image, 5, 5, "SJ 0.5", {0, 0, 0}, 2);
  const auto [w, h] = text_size("SJ 0.5", 2);
  EXPECT_EQ(w, 6 * 6 * 2);
  EXPECT_EQ(h, 16);
  int inside = 0, outside = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 100; ++x) {
      const bool ink = image(x, y)[0] == 0;
      const bool in_box = x >= 5 && x < 5 + w && y >= 5 && y < 5 + h;
      (in_box ? inside : outside) += ink;
    }
  EXPECT_GT(inside, 50);
  EXPECT_EQ(outside, 0);
}

}  // namespace
}  // namespace polyskel::render
