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
  const int n = mesh.n_vertices();
  // Row-major copy of the positions: one cache line per corner instead of three.
  std::vector<Vec3> position(static_cast<size_t>(n));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 8192), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v < range.end(); ++v) position[static_cast<size_t>(v)] = mesh.vertex(v);
  });
  // One serial pass over the faces in ascending order, each corner's angle and mixed-area share
  // scattered onto its vertex: every vertex receives its corners in the order of its incident
  // faces, as a per-vertex gather would, so the sums are deterministic. Computing each
  // triangle once and storing nothing per corner is what made this pass fast (profile in
  // docs/registration.md); pose_registration runs the two poses' passes in parallel.
  std::vector<AngleSum> angles(static_cast<size_t>(n));
  GaussianCurvature result;
  result.curvature.setZero(n);
  result.angle_defect.setZero(n);
  result.area.setZero(n);
  for (const auto& t : rings.triangles) {
    const Vec3 p[3] = {position[static_cast<size_t>(t[0])], position[static_cast<size_t>(t[1])],
                       position[static_cast<size_t>(t[2])]};
    double dot[3], double_area, corner_area[3];
    triangle_measures(p, dot, double_area, corner_area);
    for (size_t k = 0; k < 3; ++k) {
      angles[static_cast<size_t>(t[k])].add(dot[k], double_area);
      result.area(t[k]) += corner_area[k];
    }
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 8192), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v < range.end(); ++v) {
      if (rings.face_offsets[static_cast<size_t>(v)] == rings.face_offsets[static_cast<size_t>(v) + 1]) continue;
      const double full_turn = rings.on_border[static_cast<size_t>(v)] ? std::numbers::pi : 2.0 * std::numbers::pi;
      result.angle_defect(v) = full_turn - angles[static_cast<size_t>(v)].radians();
      const double area = result.area(v);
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
