// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/map_distortion.h"

#include <Eigen/SVD>

#include <cmath>

#include "polycut/detail/foldover_free_map.h"

namespace polyskel::polycut {

namespace {

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }

}  // namespace

MapDistortion map_distortion(const TriMesh& surface, const Eigen::MatrixX3d& mapped) {
  MapDistortion result;
  double input_area = 0.0, mapped_area = 0.0;
  for (int f = 0; f < surface.n_faces(); ++f) {
    input_area += triangle_area(surface.vertex(surface.F(f, 0)), surface.vertex(surface.F(f, 1)), surface.vertex(surface.F(f, 2)));
    mapped_area += triangle_area(mapped.row(surface.F(f, 0)).transpose(), mapped.row(surface.F(f, 1)).transpose(),
                                 mapped.row(surface.F(f, 2)).transpose());
  }
  if (!(input_area > 0.0) || !(mapped_area > 0.0)) {
    result.n_degenerate = surface.n_faces();
    return result;
  }
  const double scale = std::sqrt(input_area / mapped_area);  // PolyCube scaled to the input's area
  double sum_area = 0.0, angle = 0.0, area = 0.0, stretch2 = 0.0;
  for (int f = 0; f < surface.n_faces(); ++f) {
    const Vec3 a = surface.vertex(surface.F(f, 0)), b = surface.vertex(surface.F(f, 1)), c = surface.vertex(surface.F(f, 2));
    const Vec3 pa = scale * mapped.row(surface.F(f, 0)).transpose(), pb = scale * mapped.row(surface.F(f, 1)).transpose(),
               pc = scale * mapped.row(surface.F(f, 2)).transpose();
    const double A = triangle_area(a, b, c);
    if (!(A > 0.0) || !(triangle_area(pa, pb, pc) > 0.0)) {
      ++result.n_degenerate;
      continue;
    }
    const Eigen::Matrix2d P = detail::triangle_in_its_plane(a, b, c), Q = detail::triangle_in_its_plane(pa, pb, pc);
    const Eigen::Matrix2d J = Q * P.inverse();
    const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
    if (!(s(1) > 0.0)) {
      ++result.n_degenerate;
      continue;
    }
    sum_area += A;
    angle += A * 0.5 * (s(0) / s(1) + s(1) / s(0));
    area += A * 0.5 * (s(0) * s(1) + 1.0 / (s(0) * s(1)));
    stretch2 += A * 0.5 * (1.0 / (s(0) * s(0)) + 1.0 / (s(1) * s(1)));
  }
  if (sum_area > 0.0) {
    result.angle = angle / sum_area;
    result.area = area / sum_area;
    result.stretch = 1.0 / std::sqrt(stretch2 / sum_area);
  }
  return result;
}

}  // namespace polyskel::polycut
