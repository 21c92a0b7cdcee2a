// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/image_tools.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

#include "polyskel/core/error.h"

namespace polyskel::skeleton {

using render::FloatImage;
using render::Image;
using render::MaskImage;

namespace {

// Squared distances fit in int64 for any image we can allocate.
using Dist2 = std::int64_t;
constexpr Dist2 kInf = std::numeric_limits<Dist2>::max() / 4;

}  // namespace

DistanceField distance_transform(const MaskImage& mask) {
  if (mask.empty()) throw InvalidInputError("distance transform: empty image");
  // Work on a grid padded by one background pixel, so outside counts as background.
  const int W = mask.width + 2, H = mask.height + 2;
  const auto fg = [&](int x, int y) {
    return x >= 1 && y >= 1 && x <= mask.width && y <= mask.height && mask(x - 1, y - 1) != 0;
  };
  // Pass 1 (columns): nearest background row in the same column.
  std::vector<std::int32_t> col_row(static_cast<std::size_t>(W) * H);
  tbb::parallel_for(tbb::blocked_range<int>(0, W, 16), [&](const auto& range) {
    for (int x = range.begin(); x < range.end(); ++x) {
      int last = -1;
      for (int y = 0; y < H; ++y) {
        if (!fg(x, y)) last = y;
        col_row[static_cast<std::size_t>(y) * W + x] = last;
      }
      last = -1;
      for (int y = H - 1; y >= 0; --y) {
        if (!fg(x, y)) last = y;
        auto& r = col_row[static_cast<std::size_t>(y) * W + x];
        if (last >= 0 && (r < 0 || last - y < y - r)) r = last;
      }
    }
  });
  // Pass 2 (rows): lower envelope of parabolas (x - x')^2 + g(x')^2 [Felzenszwalb-Huttenlocher].
  DistanceField field;
  field.distance = FloatImage(mask.width, mask.height, 0.0f);
  field.nearest_x = Image<std::int32_t>(mask.width, mask.height, 0);
  field.nearest_y = Image<std::int32_t>(mask.width, mask.height, 0);
  tbb::parallel_for(tbb::blocked_range<int>(1, H - 1, 8), [&](const auto& range) {
    std::vector<Dist2> g(static_cast<std::size_t>(W));
    std::vector<int> v(static_cast<std::size_t>(W));
    std::vector<double> z(static_cast<std::size_t>(W) + 1);
    for (int y = range.begin(); y < range.end(); ++y) {
      for (int x = 0; x < W; ++x) {
        const int r = col_row[static_cast<std::size_t>(y) * W + x];
        g[static_cast<std::size_t>(x)] = r < 0 ? kInf : static_cast<Dist2>(r - y) * (r - y);
      }
      int k = 0;
      v[0] = 0;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      for (int q = 1; q < W; ++q) {
        if (g[static_cast<std::size_t>(q)] >= kInf) continue;
        while (true) {
          const int p = v[static_cast<std::size_t>(k)];
          const double s = (static_cast<double>(g[static_cast<std::size_t>(q)] + static_cast<Dist2>(q) * q) -
                            static_cast<double>(g[static_cast<std::size_t>(p)] + static_cast<Dist2>(p) * p)) /
                           (2.0 * (q - p));
          if (s <= z[static_cast<std::size_t>(k)] && k > 0) {
            --k;
            continue;
          }
          ++k;
          v[static_cast<std::size_t>(k)] = q;
          z[static_cast<std::size_t>(k)] = s;
          z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
          break;
        }
      }
      k = 0;
      for (int x = 1; x < W - 1; ++x) {
        while (z[static_cast<std::size_t>(k) + 1] < x) ++k;
        const int p = v[static_cast<std::size_t>(k)];
        const Dist2 d2 = static_cast<Dist2>(x - p) * (x - p) + g[static_cast<std::size_t>(p)];
        const int ry = col_row[static_cast<std::size_t>(y) * W + p];
        field.distance(x - 1, y - 1) = fg(x, y) ? static_cast<float>(std::sqrt(static_cast<double>(d2))) : 0.0f;
        field.nearest_x(x - 1, y - 1) = fg(x, y) ? p - 1 : x - 1;
        field.nearest_y(x - 1, y - 1) = fg(x, y) ? ry - 1 : y - 1;
      }
    }
  });
  return field;
}

void MedialAxisOptions::validate() const {
  if (!(min_chord_px >= 0.0 && std::isfinite(min_chord_px)))
    throw InvalidInputError(fmt::format("medial axis: min_chord_px must be >= 0 (got {})", min_chord_px));
  if (!(min_angle_deg >= 0.0 && min_angle_deg < 180.0))
    throw InvalidInputError(fmt::format("medial axis: min_angle_deg must be in [0, 180) (got {})", min_angle_deg));
}

MaskImage medial_axis(const MaskImage& mask, const DistanceField& field, const MedialAxisOptions& options) {
  options.validate();
  if (field.distance.width != mask.width || field.distance.height != mask.height)
    throw InvalidInputError("medial axis: distance field and mask sizes differ");
  const double sin_half = std::sin(0.5 * options.min_angle_deg * M_PI / 180.0);
  const double min_chord2 = options.min_chord_px * options.min_chord_px;
  MaskImage out(mask.width, mask.height, 0);
  // Each row writes only its own pixels and the row below's: split rows into even/odd passes.
  const auto test = [&](int px, int py, int qx, int qy) {
    const long fx = field.nearest_x(px, py), fy = field.nearest_y(px, py);
    const long gx = field.nearest_x(qx, qy), gy = field.nearest_y(qx, qy);
    const double chord2 = static_cast<double>((fx - gx) * (fx - gx) + (fy - gy) * (fy - gy));
    if (chord2 < min_chord2 || chord2 <= 0.0) return;
    // Mark the pixel of the pair closer to being equidistant from the two boundary points.
    const auto imbalance = [&](int x, int y) {
      const long a = (x - fx) * (x - fx) + (y - fy) * (y - fy);
      const long b = (x - gx) * (x - gx) + (y - gy) * (y - gy);
      return std::labs(a - b);
    };
    const bool mark_p = imbalance(px, py) <= imbalance(qx, qy);
    const int mx = mark_p ? px : qx, my = mark_p ? py : qy;
    const double d = field.distance(mx, my);
    const double need = 2.0 * d * sin_half;
    if (chord2 < need * need) return;
    out(mx, my) = 1;
  };
  for (int parity = 0; parity < 2; ++parity) {
    tbb::parallel_for(tbb::blocked_range<int>(0, (mask.height + 1 - parity) / 2, 8), [&](const auto& range) {
      for (int k = range.begin(); k < range.end(); ++k) {
        const int y = 2 * k + parity;
        for (int x = 0; x < mask.width; ++x) {
          if (!mask(x, y)) continue;
          if (x + 1 < mask.width && mask(x + 1, y)) test(x, y, x + 1, y);
          if (y + 1 < mask.height && mask(x, y + 1)) test(x, y, x, y + 1);
        }
      }
    });
  }
  return out;
}

int fill_small_holes(MaskImage& mask, std::int64_t max_area) {
  if (mask.empty() || max_area <= 0) return 0;
  // Background components, 4-connected (the dual of the 8-connected foreground), by one
  // deterministic scan with a union-find over row runs.
  const int W = mask.width, H = mask.height;
  std::vector<int> label(static_cast<std::size_t>(W) * H, -1);
  std::vector<int> parent;
  std::vector<std::int64_t> area;
  std::vector<std::uint8_t> border;
  const auto find = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a)
      a = parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    return a;
  };
  const auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent[static_cast<std::size_t>(b)] = a;
    area[static_cast<std::size_t>(a)] += area[static_cast<std::size_t>(b)];
    border[static_cast<std::size_t>(a)] |= border[static_cast<std::size_t>(b)];
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (mask(x, y)) continue;
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      const bool on_border = x == 0 || y == 0 || x == W - 1 || y == H - 1;
      const int left = x > 0 ? label[i - 1] : -1, up = y > 0 ? label[i - static_cast<std::size_t>(W)] : -1;
      int l = left >= 0 ? left : up;
      if (l < 0) {
        l = static_cast<int>(parent.size());
        parent.push_back(l);
        area.push_back(0);
        border.push_back(0);
      }
      label[i] = l;
      const int r = find(l);
      ++area[static_cast<std::size_t>(r)];
      if (on_border) border[static_cast<std::size_t>(r)] = 1;
      if (left >= 0 && up >= 0) unite(left, up);
    }
  std::vector<std::uint8_t> fill(parent.size(), 0);
  int filled = 0;
  for (std::size_t c = 0; c < parent.size(); ++c)
    if (find(static_cast<int>(c)) == static_cast<int>(c) && !border[c] && area[c] <= max_area) {
      fill[c] = 1;
      ++filled;
    }
  if (filled == 0) return 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int l = label[static_cast<std::size_t>(y) * W + x];
      if (l >= 0 && fill[static_cast<std::size_t>(find(l))]) mask(x, y) = 1;
    }
  return filled;
}

MaskImage smooth_mask(const MaskImage& mask, double sigma_px) {
  if (!(sigma_px > 0.0) || mask.empty()) return mask;
  const int pad = static_cast<int>(std::ceil(3.0 * sigma_px)) + 1;  // the kernel's support: no border effect
  cv::Mat padded(mask.height + 2 * pad, mask.width + 2 * pad, CV_32F, cv::Scalar(0));
  cv::Mat view(mask.height, mask.width, CV_8U, const_cast<std::uint8_t*>(mask.pixels.data()));
  view.convertTo(padded(cv::Rect(pad, pad, mask.width, mask.height)), CV_32F);
  cv::Mat blurred;
  cv::GaussianBlur(padded, blurred, cv::Size(2 * pad - 1, 2 * pad - 1), sigma_px, sigma_px, cv::BORDER_CONSTANT);
  MaskImage out(mask.width, mask.height, 0);
  for (int y = 0; y < mask.height; ++y) {
    const float* row = blurred.ptr<float>(y + pad) + pad;
    for (int x = 0; x < mask.width; ++x) out(x, y) = row[x] > 0.5f ? 1 : 0;
  }
  return out;
}

double boundary_roughness(const MaskImage& mask, double sigma_px) {
  std::int64_t boundary = 0;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask(x, y) && (x == 0 || y == 0 || x + 1 == mask.width || y + 1 == mask.height || !mask(x - 1, y) ||
                         !mask(x + 1, y) || !mask(x, y - 1) || !mask(x, y + 1)))
        ++boundary;
  if (boundary == 0) return 0.0;
  const MaskImage smooth = smooth_mask(mask, sigma_px);
  std::int64_t moved = 0;
  for (std::size_t i = 0; i < smooth.pixels.size(); ++i) moved += smooth.pixels[i] != mask.pixels[i];
  return static_cast<double>(moved) / static_cast<double>(boundary);
}

std::vector<Contour> find_contours(const MaskImage& mask) {
  if (mask.empty()) return {};
  cv::Mat padded(mask.height + 2, mask.width + 2, CV_8U, cv::Scalar(0));
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) padded.at<std::uint8_t>(y + 1, x + 1) = mask(x, y) ? 255 : 0;
  std::vector<std::vector<cv::Point>> curves;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(padded, curves, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<Contour> out(curves.size());
  for (std::size_t i = 0; i < curves.size(); ++i) {
    out[i].hole = hierarchy[i][3] >= 0;
    out[i].parent = hierarchy[i][3];
    out[i].points.reserve(curves[i].size());
    for (const cv::Point& p : curves[i]) out[i].points.emplace_back(p.x - 1 + 0.5, p.y - 1 + 0.5);
  }
  return out;
}

}  // namespace polyskel::skeleton
