// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/rasterizer.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

#include "polyskel/core/error.h"

namespace polyskel::render {

namespace {

constexpr int kSubpixelBits = 8;  // 1/256 pixel: exact integer edge functions
constexpr std::int64_t kOne = std::int64_t{1} << kSubpixelBits;
constexpr std::int64_t kHalf = kOne / 2;
constexpr double kClampPixels = 1 << 20;  // keeps every edge-function product below 2^60
constexpr int kBandRows = 16;

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

struct ProjectedVertex {
  std::int64_t x = 0;  // fixed-point image position
  std::int64_t y = 0;
  double depth = 0.0;
};

std::vector<ProjectedVertex> project_vertices(const TriMesh& mesh, const OrthoCamera& camera) {
  std::vector<ProjectedVertex> out(static_cast<std::size_t>(mesh.n_vertices()));
  // std::llround (halves away from zero), inline: the libm call was 3% of a skeleton's
  // instructions. |s| <= 2^28, so the truncation and the difference s - t are exact.
  const auto snap = [](double u) {
    if (!(u == u)) return std::int64_t{0};  // NaN (no rounding defined; the cast would be UB)
    const double s = std::clamp(u, -kClampPixels, kClampPixels) * static_cast<double>(kOne);
    const auto t = static_cast<std::int64_t>(s);
    const double rest = s - static_cast<double>(t);
    return t + (rest >= 0.5 ? 1 : 0) - (rest <= -0.5 ? 1 : 0);
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, mesh.n_vertices(), 4096), [&](const auto& range) {
    for (int v = range.begin(); v < range.end(); ++v) {
      const Vec3 p = mesh.vertex(v);
      const Eigen::Vector2d uv = camera.project(p);
      out[static_cast<std::size_t>(v)] = {snap(uv.x()), snap(uv.y()), camera.depth(p)};
    }
  });
  return out;
}

/// A triangle ready to scan: counter-clockwise in image coordinates, edge functions exact.
struct SetupTriangle {
  ProjectedVertex a, b, c;
  std::int64_t area2 = 0;  // twice the signed area, > 0
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;  // pixel bounding box (inclusive)
};

// Edge function of a->b at p: positive on the inner side of a counter-clockwise triangle
// (image rows grow downwards, so "counter-clockwise" here is the sign convention below).
inline std::int64_t edge(const ProjectedVertex& a, const ProjectedVertex& b, std::int64_t px,
                         std::int64_t py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

// Top-left rule for the orientation with positive area: an edge owns the pixel centres lying
// exactly on it when it is a "top" or "left" edge. Opposite edges of two neighbouring triangles
// have opposite directions, so exactly one of them owns a shared centre.
inline bool owns_boundary(const ProjectedVertex& a, const ProjectedVertex& b) {
  const std::int64_t dx = b.x - a.x;
  const std::int64_t dy = b.y - a.y;
  return dy < 0 || (dy == 0 && dx > 0);
}

bool setup_triangle(const ProjectedVertex& a, const ProjectedVertex& b0, const ProjectedVertex& c0,
                    int width, int height, SetupTriangle& t) {
  ProjectedVertex b = b0, c = c0;
  std::int64_t area2 = edge(a, b, c.x, c.y);
  if (area2 == 0) return false;  // seen edge-on: covers no pixel centre
  if (area2 < 0) {
    std::swap(b, c);
    area2 = -area2;
  }
  const std::int64_t min_x = std::min({a.x, b.x, c.x}), max_x = std::max({a.x, b.x, c.x});
  const std::int64_t min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
  // Pixel i has centre i * kOne + kHalf; keep pixels whose centre may lie in [min, max].
  // First pixel i with centre i * kOne + kHalf >= lo, last with centre <= hi.
  const auto first = [](std::int64_t lo) { return floor_div(lo - kHalf + kOne - 1, kOne); };
  const auto last = [](std::int64_t hi) { return floor_div(hi - kHalf, kOne); };
  t.x0 = static_cast<int>(std::max<std::int64_t>(0, first(min_x)));
  t.x1 = static_cast<int>(std::min<std::int64_t>(width - 1, last(max_x)));
  t.y0 = static_cast<int>(std::max<std::int64_t>(0, first(min_y)));
  t.y1 = static_cast<int>(std::min<std::int64_t>(height - 1, last(max_y)));
  if (t.x0 > t.x1 || t.y0 > t.y1) return false;
  t.a = a;
  t.b = b;
  t.c = c;
  t.area2 = area2;
  return true;
}

// Where scan_triangle writes: row-major buffers of `width` columns whose first row is image
// row `row_offset` (0 for whole images, the band's first row for BinnedTriangles).
struct Targets {
  std::uint8_t* coverage = nullptr;
  std::uint16_t* layers = nullptr;
  float* depth = nullptr;
  std::int32_t* face = nullptr;
  int width = 0;
  int row_offset = 0;
  std::vector<std::vector<float>>* fragments = nullptr;  // all depths per pixel
};

void scan_triangle(const SetupTriangle& t, int face, int row_begin, int row_end, const Targets& out) {
  const int y0 = std::max(t.y0, row_begin), y1 = std::min(t.y1, row_end - 1);
  if (y0 > y1) return;
  const bool own_bc = owns_boundary(t.b, t.c), own_ca = owns_boundary(t.c, t.a),
             own_ab = owns_boundary(t.a, t.b);
  // Edge-function step: one pixel to the right adds -(dy) * kOne.
  const std::int64_t bc_dy = (t.c.y - t.b.y) * kOne;
  const std::int64_t ca_dy = (t.a.y - t.c.y) * kOne;
  const std::int64_t ab_dy = (t.b.y - t.a.y) * kOne;
  const std::int64_t px0 = t.x0 * kOne + kHalf;
  const double inv_area = 1.0 / static_cast<double>(t.area2);
  const int width = out.width;
  for (int y = y0; y <= y1; ++y) {
    const std::int64_t py = y * kOne + kHalf;
    std::int64_t w0 = edge(t.b, t.c, px0, py);
    std::int64_t w1 = edge(t.c, t.a, px0, py);
    std::int64_t w2 = edge(t.a, t.b, px0, py);
    const std::size_t row = static_cast<std::size_t>(y - out.row_offset) * static_cast<std::size_t>(width);
    for (int x = t.x0; x <= t.x1; ++x, w0 -= bc_dy, w1 -= ca_dy, w2 -= ab_dy) {
      const bool inside = (w0 > 0 || (w0 == 0 && own_bc)) && (w1 > 0 || (w1 == 0 && own_ca)) &&
                          (w2 > 0 || (w2 == 0 && own_ab));
      if (!inside) continue;
      const std::size_t i = row + static_cast<std::size_t>(x);
      if (out.coverage) out.coverage[i] = 1;
      if (out.layers && out.layers[i] < std::numeric_limits<std::uint16_t>::max()) ++out.layers[i];
      if (out.fragments) {
        const double d = (static_cast<double>(w0) * t.a.depth + static_cast<double>(w1) * t.b.depth +
                          static_cast<double>(w2) * t.c.depth) * inv_area;
        (*out.fragments)[i].push_back(static_cast<float>(d));
      }
      if (out.depth) {
        const double d = (static_cast<double>(w0) * t.a.depth + static_cast<double>(w1) * t.b.depth +
                          static_cast<double>(w2) * t.c.depth) * inv_area;
        const float df = static_cast<float>(d);
        float& cur = out.depth[i];
        std::int32_t& id = out.face[i];
        if (df < cur || (df == cur && face < id)) {
          cur = df;
          id = face;
        }
      }
    }
  }
}

void check_inputs(const TriMesh& mesh, const OrthoCamera& camera) {
  if (camera.width <= 0 || camera.height <= 0 || !(camera.pixel_size > 0.0))
    throw InvalidInputError(fmt::format("rasterize: bad camera ({} x {}, pixel size {})", camera.width,
                                        camera.height, camera.pixel_size));
  if (mesh.n_faces() > 0) {
    const int lo = mesh.F.minCoeff(), hi = mesh.F.maxCoeff();
    if (lo < 0 || hi >= mesh.n_vertices())
      throw InvalidInputError(fmt::format("rasterize: face index out of range [0, {})", mesh.n_vertices()));
  }
}

}  // namespace

// Triangles set up and binned into bands of kBandRows rows (CSR, face order kept in each band).
struct BinnedTriangles::Impl {
  int width = 0, height = 0;
  std::vector<SetupTriangle> tris;
  std::vector<int> start;  // band b lists faces list[start[b] .. start[b+1])
  std::vector<int> list;

  Impl(const TriMesh& mesh, const OrthoCamera& camera) : width(camera.width), height(camera.height) {
    const std::vector<ProjectedVertex> pv = project_vertices(mesh, camera);
    const int n_faces = mesh.n_faces();
    tris.resize(static_cast<std::size_t>(n_faces));
    std::vector<std::uint8_t> valid(static_cast<std::size_t>(n_faces), 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, n_faces, 2048), [&](const auto& range) {
      for (int f = range.begin(); f < range.end(); ++f) {
        const auto& F = mesh.F;
        valid[static_cast<std::size_t>(f)] = setup_triangle(
            pv[static_cast<std::size_t>(F(f, 0))], pv[static_cast<std::size_t>(F(f, 1))],
            pv[static_cast<std::size_t>(F(f, 2))], width, height, tris[static_cast<std::size_t>(f)]);
      }
    });
    const int n_bands = (height + kBandRows - 1) / kBandRows;
    start.assign(static_cast<std::size_t>(n_bands) + 1, 0);
    for (int f = 0; f < n_faces; ++f) {
      if (!valid[static_cast<std::size_t>(f)]) continue;
      const auto& t = tris[static_cast<std::size_t>(f)];
      for (int b = t.y0 / kBandRows; b <= t.y1 / kBandRows; ++b) ++start[static_cast<std::size_t>(b) + 1];
    }
    for (int b = 0; b < n_bands; ++b) start[static_cast<std::size_t>(b) + 1] += start[static_cast<std::size_t>(b)];
    list.resize(static_cast<std::size_t>(start.back()));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int f = 0; f < n_faces; ++f) {
      if (!valid[static_cast<std::size_t>(f)]) continue;
      const auto& t = tris[static_cast<std::size_t>(f)];
      for (int b = t.y0 / kBandRows; b <= t.y1 / kBandRows; ++b)
        list[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = f;
    }
  }

  [[nodiscard]] int n_bands() const { return static_cast<int>(start.size()) - 1; }

  // Rows [row_begin, row_end) of band b, in face order.
  void scan_band(int b, int row_begin, int row_end, const Targets& targets) const {
    const int r0 = std::max(row_begin, b * kBandRows), r1 = std::min({row_end, height, (b + 1) * kBandRows});
    if (r0 >= r1) return;
    for (int k = start[static_cast<std::size_t>(b)]; k < start[static_cast<std::size_t>(b) + 1]; ++k) {
      const int f = list[static_cast<std::size_t>(k)];
      scan_triangle(tris[static_cast<std::size_t>(f)], f, r0, r1, targets);
    }
  }

  // Whole image, bands in parallel.
  void scan_all(const Targets& targets) const {
    tbb::parallel_for(tbb::blocked_range<int>(0, n_bands(), 1), [&](const auto& range) {
      for (int b = range.begin(); b < range.end(); ++b) scan_band(b, 0, height, targets);
    });
  }
};

BinnedTriangles::BinnedTriangles(const TriMesh& mesh, const OrthoCamera& camera) {
  check_inputs(mesh, camera);
  impl_ = std::make_shared<const Impl>(mesh, camera);
}

int BinnedTriangles::width() const { return impl_->width; }
int BinnedTriangles::height() const { return impl_->height; }

void BinnedTriangles::depth_rows(int row_begin, int row_end, float* depth, std::int32_t* face) const {
  row_begin = std::max(row_begin, 0);
  row_end = std::min(row_end, impl_->height);
  if (row_begin >= row_end) return;
  Targets targets;
  targets.depth = depth;
  targets.face = face;
  targets.width = impl_->width;
  targets.row_offset = row_begin;
  for (int b = row_begin / kBandRows; b <= (row_end - 1) / kBandRows; ++b) impl_->scan_band(b, row_begin, row_end, targets);
}

namespace {

void rasterize_into(const TriMesh& mesh, const OrthoCamera& camera, const Targets& targets) {
  BinnedTriangles::Impl(mesh, camera).scan_all(targets);
}

}  // namespace

RasterBuffers rasterize(const TriMesh& mesh, const OrthoCamera& camera, const RasterOptions& options) {
  check_inputs(mesh, camera);
  const int w = camera.width, h = camera.height;
  RasterBuffers buffers;
  Targets targets;
  targets.width = w;
  if (options.coverage) {
    buffers.coverage = MaskImage(w, h, 0);
    targets.coverage = buffers.coverage.pixels.data();
  }
  if (options.layer_count) {
    buffers.layers = LayerImage(w, h, 0);
    targets.layers = buffers.layers.pixels.data();
  }
  if (options.depth) {
    buffers.depth = FloatImage(w, h, std::numeric_limits<float>::infinity());
    buffers.face = IndexImage(w, h, -1);
    targets.depth = buffers.depth.pixels.data();
    targets.face = buffers.face.pixels.data();
  }
  if (mesh.n_faces() == 0 || !(options.coverage || options.layer_count || options.depth)) return buffers;
  rasterize_into(mesh, camera, targets);
  return buffers;
}

std::vector<std::vector<float>> render_depth_layers(const TriMesh& mesh, const OrthoCamera& camera) {
  check_inputs(mesh, camera);
  std::vector<std::vector<float>> fragments(static_cast<std::size_t>(camera.width) * camera.height);
  Targets targets;
  targets.width = camera.width;
  targets.fragments = &fragments;
  if (mesh.n_faces() > 0) rasterize_into(mesh, camera, targets);
  // Each pixel's list was filled by one band in face order; sorting makes it order-free anyway.
  tbb::parallel_for(std::size_t{0}, fragments.size(),
                    [&](std::size_t i) { std::sort(fragments[i].begin(), fragments[i].end()); });
  return fragments;
}

namespace {

// Coverage alone needs no depth, no face order and no bands: every covered pixel is set to 1,
// an order-independent write, so triangles are scanned straight into the mask in parallel
// chunks. Same snapping, bounding box and top-left rule as scan_triangle (same pixels).
// `positive_only`: skip the triangles of negative or zero projected area.
void scan_coverage(const ProjectedVertex& a, const ProjectedVertex& b0, const ProjectedVertex& c0,
                   bool positive_only, int width, int height, std::uint8_t* mask) {
  if (positive_only && edge(a, b0, c0.x, c0.y) <= 0) return;
  SetupTriangle t;
  if (!setup_triangle(a, b0, c0, width, height, t)) return;
  const bool own_bc = owns_boundary(t.b, t.c), own_ca = owns_boundary(t.c, t.a), own_ab = owns_boundary(t.a, t.b);
  // An edge that owns its boundary accepts w >= 0, otherwise w > 0, i.e. w - bias >= 0.
  const std::int64_t bias_bc = own_bc ? 0 : 1, bias_ca = own_ca ? 0 : 1, bias_ab = own_ab ? 0 : 1;
  const std::int64_t bc_dy = (t.c.y - t.b.y) * kOne, ca_dy = (t.a.y - t.c.y) * kOne, ab_dy = (t.b.y - t.a.y) * kOne;
  const std::int64_t px0 = t.x0 * kOne + kHalf;
  for (int y = t.y0; y <= t.y1; ++y) {
    const std::int64_t py = y * kOne + kHalf;
    std::int64_t w0 = edge(t.b, t.c, px0, py) - bias_bc;
    std::int64_t w1 = edge(t.c, t.a, px0, py) - bias_ca;
    std::int64_t w2 = edge(t.a, t.b, px0, py) - bias_ab;
    std::uint8_t* row = mask + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    for (int x = t.x0; x <= t.x1; ++x, w0 -= bc_dy, w1 -= ca_dy, w2 -= ab_dy)
      if ((w0 | w1 | w2) >= 0) std::atomic_ref<std::uint8_t>(row[x]).store(1, std::memory_order_relaxed);
  }
}

}  // namespace

MaskImage render_silhouette(const TriMesh& mesh, const OrthoCamera& camera, bool closed_oriented) {
  check_inputs(mesh, camera);
  MaskImage mask(camera.width, camera.height, 0);
  if (mesh.n_faces() == 0) return mask;
  const std::vector<ProjectedVertex> pv = project_vertices(mesh, camera);
  const auto& F = mesh.F;
  tbb::parallel_for(tbb::blocked_range<int>(0, mesh.n_faces(), 8192), [&](const auto& range) {
    for (int f = range.begin(); f < range.end(); ++f)
      scan_coverage(pv[static_cast<std::size_t>(F(f, 0))], pv[static_cast<std::size_t>(F(f, 1))],
                    pv[static_cast<std::size_t>(F(f, 2))], closed_oriented, camera.width, camera.height,
                    mask.pixels.data());
  });
  return mask;
}

LayerImage render_layer_count(const TriMesh& mesh, const OrthoCamera& camera) {
  RasterOptions options;
  options.coverage = false;
  options.layer_count = true;
  return rasterize(mesh, camera, options).layers;
}

}  // namespace polyskel::render
