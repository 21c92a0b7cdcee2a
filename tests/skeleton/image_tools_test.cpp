// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/image_tools.h"

#include <gtest/gtest.h>

#include <cmath>

namespace polyskel::skeleton {
namespace {

using render::MaskImage;

MaskImage rectangle(int w, int h, int x0, int y0, int x1, int y1) {
  MaskImage m(w, h, 0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) m(x, y) = 1;
  return m;
}

TEST(DistanceTransform, exact_on_a_disc_and_a_rectangle) {
  MaskImage disc(101, 101, 0);
  for (int y = 0; y < 101; ++y)
    for (int x = 0; x < 101; ++x) disc(x, y) = std::hypot(x - 50, y - 50) <= 40.0 ? 1 : 0;
  const DistanceField f = distance_transform(disc);
  for (int y = 0; y < 101; y += 5)
    for (int x = 0; x < 101; x += 5) {
      if (!disc(x, y)) {
        EXPECT_EQ(f.distance(x, y), 0.0f);
        continue;
      }
      // Distance to the nearest background pixel centre of a digital disc: within a pixel.
      EXPECT_NEAR(f.distance(x, y), 40.5 - std::hypot(x - 50, y - 50), 1.0);
      const int nx = f.nearest_x(x, y), ny = f.nearest_y(x, y);
      EXPECT_NEAR(std::hypot(nx - x, ny - y), f.distance(x, y), 1e-4);
    }
  // A rectangle touching the image border: outside counts as background.
  const DistanceField r = distance_transform(rectangle(20, 10, 0, 0, 20, 10));
  EXPECT_FLOAT_EQ(r.distance(0, 5), 1.0f);
  EXPECT_FLOAT_EQ(r.distance(10, 4), 5.0f);
}

TEST(MedialAxis, rectangle_axis_is_the_centre_line) {
  const MaskImage m = rectangle(120, 60, 10, 20, 110, 41);  // 100 x 21 pixels, centre row 30
  const MaskImage axis = medial_axis(m, distance_transform(m));
  int on_centre = 0, total = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (axis(x, y)) {
        ++total;
        EXPECT_TRUE(m(x, y));
        if (x > 25 && x < 95) {
          EXPECT_NEAR(y, 30, 1);  // away from the corners the axis is the middle row
          ++on_centre;
        }
      }
  EXPECT_GE(on_centre, 65);
  EXPECT_GT(total, on_centre);  // the corner branches (90-degree corners are kept)
}

TEST(MedialAxis, boundary_noise_does_not_create_long_branches) {
  MaskImage m = rectangle(200, 80, 10, 20, 190, 61);
  m(100, 19) = 1;  // a one-pixel bump on the top side
  m(60, 61) = 1;
  const MaskImage axis = medial_axis(m, distance_transform(m));
  for (int y = 0; y < m.height; ++y)
    for (int x = 40; x < 160; ++x)
      if (axis(x, y)) {
        EXPECT_NEAR(y, 40, 1) << x;
      }
}

TEST(BoundaryRoughness, grows_as_sigma_squared_on_a_disc_and_saturates_on_spikes) {
  // A smooth boundary moves by its curvature times sigma^2 / 2 (ratio of the roughness at
  // sigma and 2 sigma about 1/4); spikes narrower than sigma go at both scales (ratio near 1).
  MaskImage disc(161, 161, 0), spiky(161, 161, 0);
  for (int y = 0; y < 161; ++y)
    for (int x = 0; x < 161; ++x) {
      const double r = std::hypot(x - 80, y - 80), angle = std::atan2(y - 80, x - 80);
      disc(x, y) = r <= 60.0 ? 1 : 0;
      // One-pixel-wide spikes, 3 pixels high, every 4 pixels of the boundary.
      const bool spike = std::fmod(angle * 60.0 + 10.0 * M_PI, 4.0) < 1.0 && r <= 63.0;
      spiky(x, y) = r <= 60.0 || spike ? 1 : 0;
    }
  const double smooth_ratio = boundary_roughness(disc, 2.0) / boundary_roughness(disc, 4.0);
  const double spiky_ratio = boundary_roughness(spiky, 2.0) / boundary_roughness(spiky, 4.0);
  EXPECT_LT(boundary_roughness(disc, 2.0), 0.1);
  EXPECT_LT(smooth_ratio, 0.36);
  EXPECT_GT(spiky_ratio, 0.6);
  EXPECT_EQ(boundary_roughness(MaskImage(8, 8, 0), 2.0), 0.0);
}

TEST(Contours, annulus_has_an_outer_contour_and_a_hole) {
  MaskImage m(64, 64, 0);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double r = std::hypot(x - 32, y - 32);
      m(x, y) = (r <= 25 && r >= 10) ? 1 : 0;
    }
  const auto contours = find_contours(m);
  ASSERT_EQ(contours.size(), 2u);
  int holes = 0;
  for (const auto& c : contours) {
    holes += c.hole ? 1 : 0;
    for (const auto& p : c.points) {
      const double r = std::hypot(p.x() - 32.5, p.y() - 32.5);
      EXPECT_TRUE(c.hole ? std::abs(r - 10) < 1.5 : std::abs(r - 25) < 1.5);
    }
  }
  EXPECT_EQ(holes, 1);
}

TEST(FillSmallHoles, fills_pinholes_keeps_large_holes_and_the_outside) {
  // A 60 x 60 square with a 2 x 2 pinhole, a 3-pixel diagonal crack (4-connected pieces) and a
  // 20 x 20 hole; a concavity open to the border stays background.
  MaskImage m(80, 80, 0);
  for (int y = 10; y < 70; ++y)
    for (int x = 0; x < 70; ++x) m(x, y) = 1;
  for (int y = 0; y < 10; ++y) m(30, y) = 0;
  m(15, 15) = m(16, 15) = m(15, 16) = m(16, 16) = 0;
  m(60, 60) = m(61, 61) = m(62, 62) = 0;
  for (int y = 30; y < 50; ++y)
    for (int x = 30; x < 50; ++x) m(x, y) = 0;
  for (int y = 40; y < 45; ++y) m(0, y) = 0;  // a notch touching the border
  MaskImage filled = m;
  EXPECT_EQ(fill_small_holes(filled, 10), 4);  // the pinhole and the three crack pixels
  EXPECT_EQ(filled(15, 15), 1);
  EXPECT_EQ(filled(61, 61), 1);
  EXPECT_EQ(filled(40, 40), 0);
  EXPECT_EQ(filled(0, 42), 0);
  EXPECT_EQ(filled(75, 75), 0);
  MaskImage all = m;
  EXPECT_EQ(fill_small_holes(all, 400), 5);
  EXPECT_EQ(all(40, 40), 1);
  EXPECT_EQ(all(75, 75), 0);
  MaskImage none = m;
  EXPECT_EQ(fill_small_holes(none, 0), 0);
  EXPECT_EQ(none.pixels, m.pixels);
}


TEST(SmoothMask, removes_one_pixel_spikes_and_keeps_the_body) {
  // A 40 x 40 square with 1-pixel-wide spikes, 4 pixels long, every 5 pixels along its top.
  MaskImage m(64, 64, 0);
  for (int y = 12; y < 52; ++y)
    for (int x = 12; x < 52; ++x) m(x, y) = 1;
  for (int x = 14; x < 50; x += 5)
    for (int y = 8; y < 12; ++y) m(x, y) = 1;
  const MaskImage s = smooth_mask(m, 1.5);
  for (int x = 14; x < 50; x += 5) EXPECT_EQ(s(x, 9), 0);  // spikes gone
  for (int y = 14; y < 50; ++y)
    for (int x = 14; x < 50; ++x) EXPECT_EQ(s(x, y), 1);  // interior kept
  EXPECT_EQ(s(32, 12), 1);                                // straight sides stay in place
  EXPECT_EQ(s(32, 11), 0);
  EXPECT_EQ(s(12, 32), 1);
  EXPECT_EQ(s(11, 32), 0);
  EXPECT_EQ(smooth_mask(m, 0.0).pixels, m.pixels);
}

}  // namespace
}  // namespace polyskel::skeleton
