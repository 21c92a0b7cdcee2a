// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/accurate_slices.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "polyskel/core/error.h"

namespace polyskel::skeleton::detail {

namespace {

// Height of image row y's plane above the centre, in pixels (row centres at y + 1/2).
double row_height(int y, int height) { return 0.5 * height - (y + 0.5); }

// Image rows whose plane cuts a triangle with heights in [lo, hi]: lo < plane <= hi.
void rows_cut(double lo, double hi, int height, int& first, int& last) {
  first = std::max(0, static_cast<int>(std::floor(0.5 * height - 0.5 - hi)));
  last = std::min(height - 1, static_cast<int>(std::ceil(0.5 * height - 0.5 - lo)));
}

// ceil() as an int without the libm call (no rounding instruction on baseline x86-64).
inline int ceil_int(float v) {
  const int i = static_cast<int>(v);
  return i + (v > static_cast<float>(i) ? 1 : 0);
}

}  // namespace

RowSlices::RowSlices(const TriMesh& mesh, const render::OrthoCamera& camera) : slicing_(camera) {
  if (mesh.n_faces() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.n_vertices()))
    throw InvalidInputError(fmt::format("row slices: face index out of range [0, {})", mesh.n_vertices()));
  const int H = camera.height;
  const Vec3 up = camera.up();
  // Positions in pixels relative to the centre: height along `up`, in-plane (f, g) components.
  f_ = up.unitOrthogonal();
  g_ = up.cross(f_);
  std::vector<Eigen::Vector2d> q(static_cast<std::size_t>(mesh.n_vertices()));
  std::vector<double> h(q.size());
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const Vec3 p = (mesh.vertex(v) - camera.center) / camera.pixel_size;
    q[static_cast<std::size_t>(v)] = {f_.dot(p), g_.dot(p)};
    h[static_cast<std::size_t>(v)] = up.dot(p);
  }
  // The cut point of edge (i, j) with the plane at height `plane`, from the lower index.
  const auto cut = [&](int i, int j, double plane) -> Eigen::Vector2f {
    if (i > j) std::swap(i, j);
    const double hi = h[static_cast<std::size_t>(i)], hj = h[static_cast<std::size_t>(j)];
    const double s = (plane - hi) / (hj - hi);
    const Eigen::Vector2d p = q[static_cast<std::size_t>(i)] + s * (q[static_cast<std::size_t>(j)] - q[static_cast<std::size_t>(i)]);
    return p.cast<float>();
  };
  // Two passes over the faces (count, then fill): rows in CSR, faces in order.
  row_start_.assign(static_cast<std::size_t>(H) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (int y = 0; y < H; ++y) row_start_[static_cast<std::size_t>(y) + 1] += row_start_[static_cast<std::size_t>(y)];
      segments_.resize(static_cast<std::size_t>(row_start_.back()));
      fill.assign(row_start_.begin(), row_start_.end() - 1);
    }
    for (int f = 0; f < mesh.n_faces(); ++f) {
      const std::array<int, 3> v{mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
      const std::array<double, 3> hv{h[static_cast<std::size_t>(v[0])], h[static_cast<std::size_t>(v[1])],
                                     h[static_cast<std::size_t>(v[2])]};
      int first = 0, last = -1;
      rows_cut(std::min({hv[0], hv[1], hv[2]}), std::max({hv[0], hv[1], hv[2]}), H, first, last);
      for (int y = first; y <= last; ++y) {
        const double plane = row_height(y, H);
        std::array<bool, 3> above{};
        for (int k = 0; k < 3; ++k) above[static_cast<std::size_t>(k)] = hv[static_cast<std::size_t>(k)] >= plane;
        if (above[0] == above[1] && above[1] == above[2]) continue;
        if (pass == 0) {
          ++row_start_[static_cast<std::size_t>(y) + 1];
          continue;
        }
        // Exactly two edges change side.
        Eigen::Vector2f ends[2];
        int n = 0;
        for (int k = 0; k < 3; ++k) {
          const int k2 = (k + 1) % 3;
          if (above[static_cast<std::size_t>(k)] != above[static_cast<std::size_t>(k2)])
            ends[n++] = cut(v[static_cast<std::size_t>(k)], v[static_cast<std::size_t>(k2)], plane);
        }
        segments_[static_cast<std::size_t>(fill[static_cast<std::size_t>(y)]++)] = {ends[0], ends[1]};
      }
    }
  }
}

void RowSlices::check_camera(const render::OrthoCamera& camera) const {
  const auto same = [](const Vec3& a, const Vec3& b, double tol) { return (a - b).norm() <= tol; };
  const double scale = slicing_.pixel_size;
  if (camera.width != slicing_.width || camera.height != slicing_.height ||
      std::abs(camera.pixel_size - scale) > 1e-9 * scale || !same(camera.up(), slicing_.up(), 1e-9) ||
      !same(camera.center, slicing_.center, 1e-9 * scale * std::max(camera.width, camera.height)))
    throw InvalidInputError("row slices: the camera is not one of the sliced sequence");
}

template <class ColumnFn>
void RowSlices::for_each_column(const render::OrthoCamera& camera, ColumnFn&& column) const {
  check_camera(camera);
  const int W = camera.width, H = camera.height;
  const Vec3 right = camera.right(), toward = camera.view_direction();  // depth = -back . (p - centre)
  const Eigen::Vector2f r(static_cast<float>(right.dot(f_)), static_cast<float>(right.dot(g_)));
  const Eigen::Vector2f t(static_cast<float>(toward.dot(f_)), static_cast<float>(toward.dot(g_)));
  const float half_w = 0.5F * static_cast<float>(W);
  // Per column of a row, up to kSlots crossings in place; more (rare: folds, thin shells
  // seen edge-on) spill into a list.
  constexpr int kSlots = 8;
  std::vector<float> slot(static_cast<std::size_t>(W) * kSlots);
  std::vector<int> count(static_cast<std::size_t>(W), 0);
  std::vector<int> touched;
  std::vector<std::pair<int, float>> spill;
  std::vector<float> column_depths;
  for (int y = 0; y < H; ++y) {
    touched.clear();
    spill.clear();
    for (int k = row_start_[static_cast<std::size_t>(y)]; k < row_start_[static_cast<std::size_t>(y) + 1]; ++k) {
      const Segment& s = segments_[static_cast<std::size_t>(k)];
      float u0 = r.dot(s.a) + half_w, u1 = r.dot(s.b) + half_w;
      const Eigen::Vector2f* a = &s.a;
      const Eigen::Vector2f* b = &s.b;
      if (u1 < u0) {
        std::swap(u0, u1);
        std::swap(a, b);
      }
      // Pixel centres x + 1/2 in [u0, u1).
      const int x0 = std::max(0, ceil_int(u0 - 0.5F));
      const int x1 = std::min(W - 1, ceil_int(u1 - 0.5F) - 1);
      if (x0 > x1) continue;
      const float d0 = t.dot(*a), slope = (t.dot(*b) - d0) / (u1 - u0);
      for (int x = x0; x <= x1; ++x) {
        const float d = d0 + (static_cast<float>(x) + 0.5F - u0) * slope;
        int& c = count[static_cast<std::size_t>(x)];
        if (c == 0) touched.push_back(x);
        if (c < kSlots)
          slot[static_cast<std::size_t>(x) * kSlots + static_cast<std::size_t>(c)] = d;
        else
          spill.emplace_back(x, d);
        ++c;
      }
    }
    std::sort(touched.begin(), touched.end());
    for (int x : touched) {
      int& c = count[static_cast<std::size_t>(x)];
      float* first = slot.data() + static_cast<std::size_t>(x) * kSlots;
      float* last = first + std::min(c, kSlots);
      if (c > kSlots) {
        column_depths.assign(first, last);
        for (const auto& [sx, d] : spill)
          if (sx == x) column_depths.push_back(d);
        first = column_depths.data();
        last = first + column_depths.size();
      }
      for (float* it = first + 1; it < last; ++it)  // a few crossings: insertion sort
        for (float* jt = it; jt > first && *(jt - 1) > *jt; --jt) std::swap(*(jt - 1), *jt);
      column(x, y, first, last);
      c = 0;
    }
  }
}

RowSlices::View RowSlices::render(const render::OrthoCamera& camera, double merge_px) const {
  View out{render::MaskImage(camera.width, camera.height, 0), render::LayerImage(camera.width, camera.height, 0)};
  const float merge = static_cast<float>(merge_px);
  for_each_column(camera, [&](int x, int y, const float* first, const float* last) {
    int sheets = 1;
    for (const float* it = first + 1; it != last; ++it) sheets += (*it - *(it - 1) > merge) ? 1 : 0;
    const std::size_t i = out.coverage.index(x, y);
    out.coverage.pixels[i] = 1;
    out.sheets.pixels[i] = static_cast<std::uint16_t>(std::min(sheets, 65535));
  });
  return out;
}

RowSlices::Crossings RowSlices::crossings(const render::OrthoCamera& camera) const {
  // Columns come row by row, left to right: pixel order. Depths to world units
  // (OrthoCamera::depth).
  Crossings out;
  out.start.assign(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height) + 1, 0);
  const float scale = static_cast<float>(camera.pixel_size);
  std::size_t next = 0;
  for_each_column(camera, [&](int x, int y, const float* first, const float* last) {
    const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(x);
    for (; next < i; ++next) out.start[next + 1] = static_cast<int>(out.depth.size());
    for (const float* it = first; it != last; ++it) out.depth.push_back(*it * scale);
    out.start[i + 1] = static_cast<int>(out.depth.size());
    next = i + 1;
  });
  for (; next + 1 < out.start.size(); ++next) out.start[next + 1] = static_cast<int>(out.depth.size());
  return out;
}

}  // namespace polyskel::skeleton::detail
