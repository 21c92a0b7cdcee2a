// SPDX-License-Identifier: GPL-3.0-or-later
// SLS filters of the accurate skeleton (thesis §3.1.3, Eq. 4.3, Eq. 4.4) on analytic 2D
// shapes, and the scanline matching of §5.2.2 on synthetic tracks.

#include <gtest/gtest.h>

#include <cmath>

#include "polyskel/core/error.h"
#include "polyskel/skeleton/contour_symmetry.h"
#include "polyskel/skeleton/symmetry_matching.h"

namespace polyskel::skeleton {
namespace {

using render::LayerImage;
using render::MaskImage;

MaskImage box_mask(int w, int h, const std::vector<std::array<int, 4>>& boxes) {
  MaskImage m(w, h, 0);
  for (const auto& b : boxes)
    for (int y = b[1]; y < b[3]; ++y)
      for (int x = b[0]; x < b[2]; ++x) m(x, y) = 1;
  return m;
}

std::vector<SymmetryPoint> kept(const ContourSymmetry& s) {
  std::vector<SymmetryPoint> out;
  for (const SymmetryPoint& p : s.points)
    if (p.unique && p.occlusion_free) out.push_back(p);
  return out;
}

TEST(ContourSymmetry, RectangleGivesItsMidlineAwayFromTheEnds) {
  // 200 x 60 pixels: x in [20, 220), y in [40, 100); midline y = 70.
  const MaskImage m = box_mask(240, 140, {{20, 40, 220, 100}});
  const ContourSymmetry s = contour_symmetry(m, LayerImage{});
  const auto k = kept(s);
  ASSERT_GT(k.size(), 100U);
  double xmin = 1e9, xmax = -1e9;
  for (const SymmetryPoint& p : k) {
    EXPECT_NEAR(p.position.y(), 70.0, 0.75);
    EXPECT_NEAR(std::abs(p.axis.x()), 1.0, 0.05);  // the axis runs along the rectangle
    if (p.position.x() > 60.0 && p.position.x() < 180.0) {
      EXPECT_NEAR(p.thickness_px, 30.0, 1.0);  // half the width
    }
    xmin = std::min(xmin, p.position.x());
    xmax = std::max(xmax, p.position.x());
  }
  // Covered from end to end, but not into the corners: the corner bisectors (45 degree
  // chords) are outside the region of support.
  EXPECT_GT(xmin, 20.0 + 10.0);
  EXPECT_LT(xmax, 220.0 - 10.0);
  EXPECT_LT(xmin, 60.0);
  EXPECT_GT(xmax, 180.0);
}

TEST(ContourSymmetry, LShapeKeepsBothArmAxesAndNoCornerBranch) {
  // Vertical arm x in [20, 80), y in [20, 220); horizontal arm x in [20, 220), y in [160, 220).
  const MaskImage m = box_mask(240, 240, {{20, 20, 80, 220}, {20, 160, 220, 220}});
  const auto k = kept(contour_symmetry(m, LayerImage{}));
  int vertical = 0, horizontal = 0;
  for (const SymmetryPoint& p : k) {
    // Every kept point is on an arm axis (x = 50 or y = 190, up to where they meet): the
    // medial axis' branch along the corner diagonal is not a local symmetry of a cone.
    const bool on_v = std::abs(p.position.x() - 50.0) < 1.5 && p.position.y() < 191.5;
    const bool on_h = std::abs(p.position.y() - 190.0) < 1.5 && p.position.x() > 48.5;
    EXPECT_TRUE(on_v || on_h) << p.position.transpose() << " a " << p.a.transpose() << " b " << p.b.transpose();
    vertical += on_v ? 1 : 0;
    horizontal += on_h ? 1 : 0;
  }
  EXPECT_GT(vertical, 100);
  EXPECT_GT(horizontal, 100);
}

TEST(ContourSymmetry, DiscSymmetryCollapsesToItsCentre) {
  // A disc is symmetric about every diameter: within the region of support its SLS is the
  // centre (the one point every chord through it shares), with the disc's radius.
  MaskImage m(200, 200, 0);
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) m(x, y) = std::hypot(x + 0.5 - 100.0, y + 0.5 - 100.0) < 60.0 ? 1 : 0;
  const ContourSymmetry s = contour_symmetry(m, LayerImage{});
  EXPECT_GT(s.points.size(), 100U);
  for (const SymmetryPoint& p : s.points) {
    EXPECT_LT((p.position - Eigen::Vector2d(100, 100)).norm(), 0.3 * 60.0);
    if (p.unique) {
      EXPECT_LT((p.position - Eigen::Vector2d(100, 100)).norm(), 5.0);
    }
  }
}

TEST(ContourSymmetry, OverlappingDiscsLoseTheChordsThroughTheOcclusion) {
  // Two discs of radius 50 at x = 100 and x = 170 (lens x in [120, 150]); Phi = 2 inside one
  // disc, 4 inside both (the second disc in front of the first).
  const int W = 280, H = 200;
  MaskImage m(W, H, 0);
  LayerImage phi(W, H, 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      const bool a = std::hypot(cx - 100.0, cy - 100.0) < 50.0, b = std::hypot(cx - 170.0, cy - 100.0) < 50.0;
      m(x, y) = (a || b) ? 1 : 0;
      phi(x, y) = static_cast<std::uint16_t>((a ? 2 : 0) + (b ? 2 : 0));
    }
  const ContourSymmetry without = contour_symmetry(m, LayerImage{});
  const ContourSymmetry with = contour_symmetry(m, phi);
  ASSERT_EQ(without.points.size(), with.points.size());
  int neck_unique = 0, chords_through_lens = 0;
  for (std::size_t i = 0; i < with.points.size(); ++i) {
    const SymmetryPoint& p = with.points[i];
    EXPECT_EQ(p.unique, without.points[i].unique);
    EXPECT_TRUE(without.points[i].occlusion_free);
    // Does the chord cross the lens (away from its ends)?
    bool crosses = false;
    for (int t = 1; t < 20; ++t) {
      const Eigen::Vector2d q = p.a + (p.b - p.a) * (t / 20.0);
      const bool in_a = (q - Eigen::Vector2d(100, 100)).norm() < 48.0, in_b = (q - Eigen::Vector2d(170, 100)).norm() < 48.0;
      crosses = crosses || (in_a && in_b);
    }
    if (crosses) {
      ++chords_through_lens;
      EXPECT_FALSE(p.occlusion_free) << p.position.transpose();
    }
    if (p.unique && std::abs(p.position.x() - 135.0) < 10.0) ++neck_unique;
  }
  // The neck between the discs has a locally unique symmetry (the line of centres), seen only
  // through the occluded lens: Eq. 4.4 keeps it, Eq. 4.3 rejects it.
  EXPECT_GT(neck_unique, 0);
  EXPECT_GT(chords_through_lens, 0);
  for (const SymmetryPoint& p : kept(with)) EXPECT_FALSE(std::abs(p.position.x() - 135.0) < 10.0);
}

TEST(ContourSymmetry, RejectsBadInput) {
  EXPECT_THROW(contour_symmetry(MaskImage{}, LayerImage{}), InvalidInputError);
  EXPECT_THROW(contour_symmetry(MaskImage(10, 10, 0), LayerImage(5, 5, 0)), InvalidInputError);
  ContourSymmetryOptions o;
  o.max_chord_angle_deg = 95.0;
  EXPECT_THROW(o.validate(), InvalidInputError);
}

TEST(SymmetryMatching, SinusoidalTrackIsOneBundleAndSeparateTracksAreTwo) {
  // A point at radius 100 px from the rotation axis seen in 3 degree steps: column
  // 200 + 100 sin(3k degrees), plus a second track 60 px away.
  std::vector<RowSample> s;
  for (int k = 0; k < 40; ++k) {
    const double c = 200.0 + 100.0 * std::sin(3.0 * k * M_PI / 180.0);
    s.push_back({k, 50, c, 10.0, 1});
    s.push_back({k, 50, c + 60.0, 10.0, 1});
    if (k < 2) s.push_back({k, 80, 300.0, 10.0, 1});  // too short
  }
  MatchingOptions o;
  o.first_link_px = 100.0 * 3.0 * M_PI / 180.0 + 2.0;
  const std::vector<Bundle> b = match_bundles(s, o);
  ASSERT_EQ(b.size(), 2U);
  for (const Bundle& x : b) {
    EXPECT_EQ(x.size(), 40U);
    const double offset = s[static_cast<std::size_t>(x[0])].column - 200.0;
    for (int id : x) EXPECT_NEAR(s[static_cast<std::size_t>(id)].column - offset, 200.0 + 100.0 * std::sin(3.0 * s[static_cast<std::size_t>(id)].view * M_PI / 180.0), 1e-9);
  }
}

TEST(SymmetryMatching, RowSamplesSlideAlongTheAxis) {
  ContourSymmetry sym;
  // A straight axis through (100, 100) at 45 degrees: points every 0.5 px.
  for (int i = -20; i <= 20; ++i) {
    SymmetryPoint p;
    p.position = Eigen::Vector2d(100.0 + 0.5 * i, 100.0 + 0.5 * i);
    p.axis = Eigen::Vector2d(1, 1).normalized();
    p.thickness_px = 8.0;
    p.unique = p.occlusion_free = true;
    sym.points.push_back(p);
  }
  const std::vector<RowSample> r = row_samples(sym, 0, 200);
  ASSERT_GE(r.size(), 15U);
  for (const RowSample& x : r) EXPECT_NEAR(x.column, x.row + 0.5, 1e-9);  // column = row on this axis
}

}  // namespace
}  // namespace polyskel::skeleton
