// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/gaussian_curvature.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>

#include "registration/detail/curvature.h"

namespace polyskel::registration {

namespace {

struct CornerMeasures {
  std::vector<double> angle;  ///< 3F corner angles
  std::vector<double> area;   ///< 3F mixed-area shares of the corners
};

/// Mixed-area shares of a triangle's corners (MDSB03, Fig. 4): the Voronoi share
/// 1/8 (|e_ab|^2 cot c + |e_ac|^2 cot b) when no angle is obtuse, otherwise half the area for
/// the obtuse corner and a quarter for the others.
void triangle_measures(const Vec3 (&p)[3], double (&angle)[3], double (&area)[3]) {
  double cot[3];
  for (int k = 0; k < 3; ++k) {
    const Vec3 u = p[(k + 1) % 3] - p[k];
    const Vec3 w = p[(k + 2) % 3] - p[k];
    const double sin_term = u.cross(w).norm();
    const double cos_term = u.dot(w);
    angle[k] = std::atan2(sin_term, cos_term);
    cot[k] = sin_term > 0.0 ? cos_term / sin_term : 0.0;
  }
  const double triangle_area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  int obtuse = -1;
  for (int k = 0; k < 3; ++k)
    if (angle[k] > 0.5 * std::numbers::pi) obtuse = k;
  if (triangle_area == 0.0) {
    area[0] = area[1] = area[2] = 0.0;
  } else if (obtuse < 0) {
    for (int k = 0; k < 3; ++k) {
      const int b = (k + 1) % 3, c = (k + 2) % 3;
      area[k] = 0.125 * ((p[b] - p[k]).squaredNorm() * cot[c] + (p[c] - p[k]).squaredNorm() * cot[b]);
    }
  } else {
    for (int k = 0; k < 3; ++k) area[k] = (k == obtuse ? 0.5 : 0.25) * triangle_area;
  }
}

CornerMeasures corner_measures(const TriMesh& mesh) {
  CornerMeasures corners;
  corners.angle.resize(3 * static_cast<size_t>(mesh.n_faces()));
  corners.area.resize(corners.angle.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, mesh.n_faces(), 2048), [&](const tbb::blocked_range<int>& range) {
    for (int f = range.begin(); f < range.end(); ++f) {
      const Vec3 p[3] = {mesh.vertex(mesh.F(f, 0)), mesh.vertex(mesh.F(f, 1)), mesh.vertex(mesh.F(f, 2))};
      double angle[3], area[3];
      triangle_measures(p, angle, area);
      for (int k = 0; k < 3; ++k) {
        corners.angle[3 * static_cast<size_t>(f) + static_cast<size_t>(k)] = angle[k];
        corners.area[3 * static_cast<size_t>(f) + static_cast<size_t>(k)] = area[k];
      }
    }
  });
  return corners;
}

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
      double angle_sum = 0.0, area = 0.0;
      for (size_t i = begin; i < end; ++i) {
        const int f = rings.faces[i];
        const int k = mesh.F(f, 0) == v ? 0 : mesh.F(f, 1) == v ? 1 : 2;
        angle_sum += corners.angle[3 * static_cast<size_t>(f) + static_cast<size_t>(k)];
        area += corners.area[3 * static_cast<size_t>(f) + static_cast<size_t>(k)];
      }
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
