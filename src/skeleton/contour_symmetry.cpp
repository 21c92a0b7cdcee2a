// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/contour_symmetry.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "polyskel/core/error.h"
#include "polyskel/skeleton/image_tools.h"

namespace polyskel::skeleton {

using Eigen::Vector2d;

void ContourSymmetryOptions::validate() const {
  const auto fail = [](const std::string& what) { throw InvalidInputError("contour symmetry: " + what); };
  if (!(smoothing_px >= 0.0 && smoothing_px <= 50.0)) fail(fmt::format("smoothing_px must be in [0, 50] (got {})", smoothing_px));
  if (!(max_chord_angle_deg > 0.0 && max_chord_angle_deg < 90.0))
    fail(fmt::format("max_chord_angle_deg must be in (0, 90) (got {})", max_chord_angle_deg));
  if (!(same_point_px >= 0.0)) fail(fmt::format("same_point_px must be >= 0 (got {})", same_point_px));
  if (!(competitor_thickness_ratio >= 0.0)) fail("competitor_thickness_ratio must be >= 0");
  if (max_layers < 1) fail(fmt::format("max_layers must be >= 1 (got {})", max_layers));
  if (!(phi_margin_px >= 0.0)) fail("phi_margin_px must be >= 0");
  if (!(min_thickness_px >= 0.0)) fail("min_thickness_px must be >= 0");
}

std::size_t ContourSymmetry::count_kept() const {
  return static_cast<std::size_t>(
      std::count_if(points.begin(), points.end(), [](const SymmetryPoint& p) { return p.unique && p.occlusion_free; }));
}

namespace {

// floor() as an int without the libm call (x86-64 without SSE4.1 has no rounding instruction;
// this runs for every chord sample).
inline int floor_int(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i ? 1 : 0);
}

struct Sample {
  Vector2d p;       // smoothed position
  Vector2d n;       // inward unit normal
  int contour = 0;  // contour id
  int next = 0;     // index of the next sample along the same contour
};

// Contour samples bucketed by grid cell, each cell's samples contiguous and in index order,
// position and normal beside the index: the SLS search reads these for ~80 samples per
// contour sample and rejects most of them on the first two dot products.
struct SampleGrid {
  struct Entry {
    double x, y, nx, ny;
    int sample;
  };
  std::vector<int> begin;  // cell c holds entries[begin[c], begin[c + 1])
  std::vector<Entry> entries;

  SampleGrid(const std::vector<Sample>& samples, const std::vector<int>& cell_id, int n_cells)
      : begin(static_cast<std::size_t>(n_cells) + 1, 0), entries(samples.size()) {
    for (int c : cell_id) ++begin[static_cast<std::size_t>(c) + 1];
    for (std::size_t c = 1; c < begin.size(); ++c) begin[c] += begin[c - 1];
    std::vector<int> fill(begin.begin(), begin.end() - 1);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Sample& S = samples[i];
      entries[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_id[i])]++)] = {S.p.x(), S.p.y(), S.n.x(), S.n.y(),
                                                                                          static_cast<int>(i)};
    }
  }
};

// Gaussian smoothing of a closed polyline (circular convolution), then inward normals.
void append_smoothed(const std::vector<Vector2d>& pts, double sigma, const render::MaskImage& mask, int contour_id,
                     std::vector<Sample>& out) {
  const int n = static_cast<int>(pts.size());
  const int radius = std::min(n / 2 - 1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> w(static_cast<std::size_t>(std::max(radius, 0)) + 1, 1.0);
  if (sigma > 0.0)
    for (int k = 0; k <= radius; ++k) w[static_cast<std::size_t>(k)] = std::exp(-0.5 * k * k / (sigma * sigma));
  std::vector<Vector2d> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Vector2d acc = w[0] * pts[static_cast<std::size_t>(i)];
    double sw = w[0];
    for (int k = 1; k <= radius; ++k) {
      acc += w[static_cast<std::size_t>(k)] *
             (pts[static_cast<std::size_t>((i + k) % n)] + pts[static_cast<std::size_t>((i - k + n) % n)]);
      sw += 2.0 * w[static_cast<std::size_t>(k)];
    }
    s[static_cast<std::size_t>(i)] = acc / sw;
  }
  const std::size_t base = out.size();
  int votes = 0;
  for (int i = 0; i < n; ++i) {
    const Vector2d t = s[static_cast<std::size_t>((i + 1) % n)] - s[static_cast<std::size_t>((i - 1 + n) % n)];
    Vector2d nn(-t.y(), t.x());
    const double len = nn.norm();
    nn = len > 0 ? Vector2d(nn / len) : Vector2d(1, 0);
    const Vector2d probe = s[static_cast<std::size_t>(i)] + 1.5 * nn;
    const int px = floor_int(probe.x()), py = floor_int(probe.y());
    votes += mask.at_or(px, py, 0) ? 1 : -1;
    out.push_back({s[static_cast<std::size_t>(i)], nn, contour_id, static_cast<int>(base) + (i + 1) % n});
  }
  if (votes < 0)
    for (std::size_t i = base; i < out.size(); ++i) out[i].n = -out[i].n;
}

double bilinear(const cv::Mat& img, const Vector2d& q) {
  // Pixel (x, y) has its centre at (x + 0.5, y + 0.5).
  const double fx = q.x() - 0.5, fy = q.y() - 0.5;
  const int x0 = floor_int(fx), y0 = floor_int(fy);
  const double tx = fx - x0, ty = fy - y0;
  if (x0 >= 0 && y0 >= 0 && x0 + 1 < img.cols && y0 + 1 < img.rows) {  // the four pixels inside: no per-pixel test
    const float* r0 = img.ptr<float>(y0) + x0;
    const float* r1 = img.ptr<float>(y0 + 1) + x0;
    return (1 - ty) * ((1 - tx) * double(r0[0]) + tx * double(r0[1])) + ty * ((1 - tx) * double(r1[0]) + tx * double(r1[1]));
  }
  const auto at = [&](int x, int y) -> double {
    if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) return 0.0;
    return img.at<float>(y, x);
  };
  return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) + ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

}  // namespace

ContourSymmetry contour_symmetry(const render::MaskImage& mask, const render::LayerImage& layers,
                                 const ContourSymmetryOptions& o) {
  o.validate();
  if (mask.empty()) throw InvalidInputError("contour symmetry: empty mask");
  if (!layers.empty() && (layers.width != mask.width || layers.height != mask.height))
    throw InvalidInputError("contour symmetry: Phi image and mask differ in size");
  ContourSymmetry result;
  const int W = mask.width, H = mask.height;

  // Distance transform (image border = background), in pixels between pixel centres, over
  // the foreground's bounding box with a background ring: the same distances (the nearest
  // background pixel of an inside pixel is never beyond the ring, clamping it to the ring only
  // brings it nearer). distanceTransform takes any non-zero pixel as foreground.
  const cv::Mat bin(H, W, CV_8U, const_cast<std::uint8_t*>(mask.pixels.data()));
  const cv::Rect box = cv::boundingRect(bin);
  cv::Mat dt = cv::Mat::zeros(H, W, CV_32F);
  double dt_max = 0.0;
  if (box.area() > 0) {
    cv::Mat padded, dt_padded;
    cv::copyMakeBorder(bin(box), padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::distanceTransform(padded, dt_padded, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    dt_padded(cv::Rect(1, 1, box.width, box.height)).copyTo(dt(box));
    cv::minMaxLoc(dt(box), nullptr, &dt_max);
  }

  std::vector<Sample> samples;
  {
    const std::vector<Contour> contours = find_contours(mask);
    int id = 0;
    for (const Contour& c : contours) {
      if (c.points.size() < 8) continue;
      append_smoothed(c.points, o.smoothing_px, mask, id++, samples);
    }
  }
  result.contour_points = static_cast<int>(samples.size());
  if (samples.empty()) return result;

  const double cos_max = std::cos(o.max_chord_angle_deg * M_PI / 180.0);
  const double sin_max = std::sin(o.max_chord_angle_deg * M_PI / 180.0);
  const double max_chord = 2.0 * (dt_max / cos_max + 1.0);

  // Uniform grid over the samples. The search below visits only the cells that meet a's cone
  // of chords; the size only trades cell visits for sample visits (the result is the same):
  // a third of the longest chord, at most 12 px (callgrind, helix coarse: 1/4 and 8 px 2.25 G,
  // 1/3 and 12 px 2.19 G, 1/2 and 16 px 2.20 G instructions in contour_symmetry).
  const double cell = std::max(4.0, std::min(12.0, max_chord / 3.0));
  const int gw = static_cast<int>(std::ceil(W / cell)) + 1, gh = static_cast<int>(std::ceil(H / cell)) + 1;
  const auto cell_of = [&](const Vector2d& p, int& cx, int& cy) {
    cx = std::clamp(static_cast<int>(std::floor(p.x() / cell)), 0, gw - 1);
    cy = std::clamp(static_cast<int>(std::floor(p.y() / cell)), 0, gh - 1);
  };
  const SampleGrid grid = [&] {
    std::vector<int> cell_id(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      int cx = 0, cy = 0;
      cell_of(samples[i].p, cx, cy);
      cell_id[i] = cy * gw + cx;
    }
    return SampleGrid(samples, cell_id, gw * gh);
  }();
  // Longest contour segment: a root b lies on the segment from a sample, so a cell holds a
  // root's sample only when the cell grown by this length meets the root's cone.
  double longest_segment = 0.0;
  for (const Sample& S : samples)
    longest_segment = std::max(longest_segment, (samples[static_cast<std::size_t>(S.next)].p - S.p).norm());
  const double cell_reach = cell * std::sqrt(0.5) + longest_segment;
  const auto inside_chord = [&](const Vector2d& a, const Vector2d& b) {
    const double len = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len)));
    for (int s = 1; s < steps; ++s) {
      const Vector2d q = a + (b - a) * (static_cast<double>(s) / steps);
      if (!mask.at_or(floor_int(q.x()), floor_int(q.y()), 0)) return false;
    }
    return true;
  };

  // 1. SLS pairs: roots of psi(b) = (n_a + n_b) . (b - a) on contour segments near a. Per a,
  // the most facing root of each region is kept (roots of one symmetry, e.g. every point of
  // the opposite side of a straight tube, have midpoints within DT tan(angle) of each other).
  const double tan_max = std::tan(o.max_chord_angle_deg * M_PI / 180.0);
  struct Root {
    double score;
    SymmetryPoint s;
  };
  std::vector<Root> roots;
  for (int ia = 0; ia < static_cast<int>(samples.size()); ++ia) {
    const Sample& A = samples[static_cast<std::size_t>(ia)];
    // Longest chord from a: twice the ridge of the distance transform along a's normal (the
    // largest maximal disc a chord from a can have at its midpoint), widened by the cone.
    double ridge = 0.0;
    for (double step = 1.0; step <= 2.0 * dt_max + 2.0; step += 1.0) {
      const double d = bilinear(dt, A.p + step * A.n);
      if (d + 1.0 < ridge) break;
      ridge = std::max(ridge, d);
    }
    const double reach = std::min(max_chord, 2.0 * ((ridge + 2.0) / cos_max + 1.0));
    // Cells meeting a's cone of chords (roots are at most `far` away), grown by a segment.
    const double far = reach + longest_segment;
    Eigen::AlignedBox2d sector(A.p);
    sector.extend(A.p + far * Vector2d(cos_max * A.n.x() - sin_max * A.n.y(), sin_max * A.n.x() + cos_max * A.n.y()));
    sector.extend(A.p + far * Vector2d(cos_max * A.n.x() + sin_max * A.n.y(), -sin_max * A.n.x() + cos_max * A.n.y()));
    for (const Vector2d& e : {Vector2d(1, 0), Vector2d(-1, 0), Vector2d(0, 1), Vector2d(0, -1)})
      if (e.dot(A.n) >= cos_max) sector.extend(A.p + far * e);
    int gx0 = 0, gy0 = 0, gx1 = 0, gy1 = 0;
    cell_of(sector.min() - Vector2d::Constant(longest_segment), gx0, gy0);
    cell_of(sector.max() + Vector2d::Constant(longest_segment), gx1, gy1);
    roots.clear();
    const double reach2 = reach * reach;
    for (int gy = gy0; gy <= gy1; ++gy)
      for (int gx = gx0; gx <= gx1; ++gx) {
        // Skip cells whose every point is out of reach or outside the cone of chords of a
        // (|u . n_a| >= cos_max, tested below on each root): bounds over the cell's disc.
        const Vector2d w = Vector2d((gx + 0.5) * cell, (gy + 0.5) * cell) - A.p;
        const double wl = w.norm(), nearest = std::max(0.0, wl - cell_reach);
        if (nearest > reach || w.dot(A.n) + cell_reach < cos_max * nearest) continue;
        const int cell_index = gy * gw + gx;
        for (int k = grid.begin[static_cast<std::size_t>(cell_index)]; k < grid.begin[static_cast<std::size_t>(cell_index) + 1]; ++k) {
          const SampleGrid::Entry& e = grid.entries[static_cast<std::size_t>(k)];
          // Cheap cone tests on the segment's first end, cheapest first: a's side exact up to
          // the segment length (the root is at most that far from B0), b's side with slack
          // (its normal turns along the segment).
          const double dx = e.x - A.p.x(), dy = e.y - A.p.y();
          const double along = dx * A.n.x() + dy * A.n.y();
          if (along <= 0.0) continue;
          const double back = -(dx * e.nx + dy * e.ny);
          if (back <= 0.0) continue;
          const double l2 = dx * dx + dy * dy;
          if (l2 < 4.0 || l2 > reach2) continue;
          const double l0 = std::sqrt(l2);
          if (along < cos_max * l0 - (1.0 + cos_max) * longest_segment || back < 0.5 * cos_max * l0) continue;
          const int j = e.sample;
          if (j == ia) continue;
          const Sample& B0 = samples[static_cast<std::size_t>(j)];
          const Vector2d d0 = B0.p - A.p;
          const Sample& B1 = samples[static_cast<std::size_t>(B0.next)];
          const Vector2d d1 = B1.p - A.p;
          const double psi0 = (A.n + B0.n).dot(d0), psi1 = (A.n + B1.n).dot(d1);
          if ((psi0 > 0) == (psi1 > 0) && psi0 != 0.0) continue;
          const double t = (psi0 == psi1) ? 0.0 : psi0 / (psi0 - psi1);
          if (t < 0.0 || t > 1.0) continue;
          const Vector2d b = B0.p + t * (B1.p - B0.p);
          Vector2d nb = B0.n + t * (B1.n - B0.n);
          if (nb.norm() < 1e-9) continue;
          nb.normalize();
          const Vector2d ab = b - A.p;
          const double len = ab.norm();
          if (len < 2.0) continue;
          const Vector2d u = ab / len;
          const double score = std::min(u.dot(A.n), -u.dot(nb));
          if (score < cos_max) continue;
          const Vector2d p = 0.5 * (A.p + b);
          const double thick = bilinear(dt, p);
          if (thick < o.min_thickness_px) continue;
          if (0.5 * len > thick / cos_max + 1.0) continue;
          SymmetryPoint s;
          s.position = p;
          s.a = A.p;
          s.b = b;
          const Vector2d dn = A.n - nb;
          s.axis = Vector2d(-dn.y(), dn.x()).normalized();
          s.thickness_px = thick;
          roots.push_back({score, s});
        }
      }
    std::sort(roots.begin(), roots.end(), [](const Root& x, const Root& y) {
      return x.score > y.score || (x.score == y.score && (x.s.b.x() < y.s.b.x() || (x.s.b.x() == y.s.b.x() && x.s.b.y() < y.s.b.y())));
    });
    const std::size_t first = result.points.size();
    for (const Root& r : roots) {
      bool near_kept = false;
      for (std::size_t k = first; k < result.points.size() && !near_kept; ++k)
        near_kept = (result.points[k].position - r.s.position).norm() <= r.s.thickness_px * tan_max + 2.0;
      if (near_kept || !inside_chord(r.s.a, r.s.b)) continue;
      result.points.push_back(r.s);
    }
  }

  // 2. Eq. 4.4: the chord meets no other SLS point (thickest SLS point per pixel).
  render::FloatImage sls(W, H, 0.0F);
  for (const SymmetryPoint& s : result.points) {
    const int x = floor_int(s.position.x()), y = floor_int(s.position.y());
    if (sls.contains(x, y)) sls(x, y) = std::max(sls(x, y), static_cast<float>(s.thickness_px));
  }
  const double same_point2 = o.same_point_px * o.same_point_px;
  for (SymmetryPoint& s : result.points) {
    const double len = (s.b - s.a).norm();
    const int steps = std::max(2, static_cast<int>(std::ceil(2.0 * len)));
    bool unique = true, free = true;
    int last_x = -1, last_y = -1;
    for (int k = 0; k <= steps && (unique || free); ++k) {
      const Vector2d q = s.a + (s.b - s.a) * (static_cast<double>(k) / steps);
      const int x = floor_int(q.x()), y = floor_int(q.y());
      if (x == last_x && y == last_y) continue;
      last_x = x;
      last_y = y;
      if (!sls.contains(x, y)) continue;
      // The same tests as a plain conjunction, cheapest first: most chord pixels hold no SLS
      // point and one sheet, so the distances are computed only where they decide.
      const float competitor = sls(x, y);
      if (unique && competitor > 0.0F && competitor >= o.competitor_thickness_ratio * s.thickness_px &&
          (Vector2d(x + 0.5, y + 0.5) - s.position).squaredNorm() > same_point2)
        unique = false;
      if (free && !layers.empty() && layers(x, y) > o.max_layers &&
          std::min((q - s.a).norm(), (q - s.b).norm()) >= o.phi_margin_px)
        free = false;
    }
    s.unique = unique;
    s.occlusion_free = free;
  }
  return result;
}

}  // namespace polyskel::skeleton
