// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/gaussian_curvature.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "registration/detail/curvature.h"

namespace polyskel::registration {

namespace {

struct CornerMeasures {
  /// Per corner: (u.w, |u x w|) of its two edges u, w: the angle is their argument.
  std::vector<double> cosine;  ///< 3F values u.w
  std::vector<double> sine;    ///< 3F values |u x w| (twice the triangle area)
  std::vector<double> area;    ///< 3F mixed-area shares of the corners
};

/// Mixed-area shares of a triangle's corners (MDSB03, Fig. 4): the Voronoi share
/// 1/8 (|e_ab|^2 cot c + |e_ac|^2 cot b) when no angle is obtuse, otherwise half the area for
/// the obtuse corner and a quarter for the others. |u x w| is twice the triangle area at every
/// corner, so one cross product serves all three corners (cot = u.w / |u x w|).
void triangle_measures(const Vec3 (&p)[3], double (&dot)[3], double& double_area, double (&area)[3]) {
  const Vec3 e[3] = {p[1] - p[0], p[2] - p[1], p[0] - p[2]};  // e[k] runs from corner k to k+1
  double_area = e[0].cross(e[2]).norm();
  for (int k = 0; k < 3; ++k) dot[k] = -e[k].dot(e[(k + 2) % 3]);  // (p[k+1]-p[k]).(p[k-1]-p[k])
  if (double_area == 0.0) {
    for (int k = 0; k < 3; ++k) area[k] = 0.0;
    return;
  }
  const bool obtuse = dot[0] < 0.0 || dot[1] < 0.0 || dot[2] < 0.0;
  if (!obtuse) {
    // Voronoi share of corner k: 1/8 (|e_k|^2 cot(k+2) + |e_(k+2)|^2 cot(k+1)).
    const double scale = 0.125 / double_area;
    for (int k = 0; k < 3; ++k)
      area[k] = scale * (e[k].squaredNorm() * dot[(k + 2) % 3] + e[(k + 2) % 3].squaredNorm() * dot[(k + 1) % 3]);
  } else {
    const double triangle_area = 0.5 * double_area;
    for (int k = 0; k < 3; ++k) area[k] = (dot[k] < 0.0 ? 0.5 : 0.25) * triangle_area;
  }
}

CornerMeasures corner_measures(const TriMesh& mesh) {
  CornerMeasures corners;
  const size_t n_corners = 3 * static_cast<size_t>(mesh.n_faces());
  corners.cosine.resize(n_corners);
  corners.sine.resize(n_corners);
  corners.area.resize(n_corners);
  tbb::parallel_for(tbb::blocked_range<int>(0, mesh.n_faces(), 2048), [&](const tbb::blocked_range<int>& range) {
    for (int f = range.begin(); f < range.end(); ++f) {
      const Vec3 p[3] = {mesh.vertex(mesh.F(f, 0)), mesh.vertex(mesh.F(f, 1)), mesh.vertex(mesh.F(f, 2))};
      double dot[3], double_area, area[3];
      triangle_measures(p, dot, double_area, area);
      for (int k = 0; k < 3; ++k) {
        const size_t c = 3 * static_cast<size_t>(f) + static_cast<size_t>(k);
        corners.cosine[c] = dot[k];
        corners.sine[c] = double_area;
        corners.area[c] = area[k];
      }
    }
  });
  return corners;
}

/// Sum of corner angles as the argument of the product of the complex numbers
/// (u.w + i |u x w|): one atan2 per vertex instead of one per corner (the hot spot on 166K-
/// vertex poses). Every factor turns by less than pi, so the product crosses the positive real
/// axis exactly when its imaginary part goes from negative to non-negative: counting those
/// crossings recovers the full turns.
class AngleSum {
 public:
  void add(double cosine, double sine) {
    const double re = re_ * cosine - im_ * sine;
    const double im = re_ * sine + im_ * cosine;
    if (im_ < 0.0 && im >= 0.0) ++turns_;
    // Rescale so the product neither overflows nor underflows; the argument is unchanged.
    const double scale = std::max(std::abs(re), std::abs(im));
    re_ = scale > 0.0 ? re / scale : re;
    im_ = scale > 0.0 ? im / scale : im;
  }
  [[nodiscard]] double radians() const {
    double angle = std::atan2(im_, re_);  // (-pi, pi]
    if (angle < 0.0) angle += 2.0 * std::numbers::pi;
    return angle + 2.0 * std::numbers::pi * turns_;
  }

 private:
  double re_ = 1.0, im_ = 0.0;
  int turns_ = 0;
};

}  // namespace

namespace detail {

GaussianCurvature gaussian_curvature(const TriMesh& mesh, const OneRings& rings) {
  const CornerMeasures corners = corner_measures(mesh);
  const int n = mesh.n_vertices();
  GaussianCurvature result;
  result.curvature.setZero(n);
  result.angle_defect.setZero(n);
  result.area.setZero(n);
  // Gather per vertex in the fixed order of its incident faces: deterministic sums.
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 2048), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v < range.end(); ++v) {
      const auto begin = static_cast<size_t>(rings.face_offsets[static_cast<size_t>(v)]);
      const auto end = static_cast<size_t>(rings.face_offsets[static_cast<size_t>(v) + 1]);
      if (begin == end) continue;
      AngleSum angles;
      double area = 0.0;
      for (size_t i = begin; i < end; ++i) {
        const int f = rings.faces[i];
        const int k = mesh.F(f, 0) == v ? 0 : mesh.F(f, 1) == v ? 1 : 2;
        const size_t c = 3 * static_cast<size_t>(f) + static_cast<size_t>(k);
        angles.add(corners.cosine[c], corners.sine[c]);
        area += corners.area[c];
      }
      const double angle_sum = angles.radians();
      const double full_turn = rings.on_border[static_cast<size_t>(v)] ? std::numbers::pi : 2.0 * std::numbers::pi;
      result.angle_defect(v) = full_turn - angle_sum;
      result.area(v) = area;
      result.curvature(v) = area > 0.0 ? result.angle_defect(v) / area : 0.0;
    }
  });
  return result;
}

}  // namespace detail

GaussianCurvature compute_gaussian_curvature(const TriMesh& mesh) {
  return detail::gaussian_curvature(mesh, detail::build_one_rings(mesh));
}

}  // namespace polyskel::registration
