// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Tubes with a known axis for the centredness checks of the accurate skeleton (issue 5):
/// torus, trefoil knot, helix, closed tube of varying radius; coarse (~3K faces), fine (~50K)
/// and noisy (fine + Gaussian noise of 0.5% of the diagonal along the vertex normals).
/// Header-only so the tests and bench/skeleton share it.

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "support/shapes.h"

namespace polyskel::test {

struct AxisTube {
  std::string name;
  std::function<Vec3(double)> axis;     ///< t in [0, 1]
  std::function<double(double)> radius;
  bool closed = true;
  int genus = 1;
};

inline std::vector<AxisTube> axis_tubes() {
  const double pi = std::numbers::pi;
  return {
      {"torus", [pi](double t) { return Vec3(std::cos(2 * pi * t), std::sin(2 * pi * t), 0.0); },
       [](double) { return 0.3; }, true, 1},
      {"trefoil",
       [pi](double t) {
         const double a = 2 * pi * t;
         return Vec3(std::sin(a) + 2 * std::sin(2 * a), std::cos(a) - 2 * std::cos(2 * a), -std::sin(3 * a));
       },
       [](double) { return 0.35; }, true, 1},
      {"helix",
       [pi](double t) { return Vec3(std::cos(6 * pi * t), std::sin(6 * pi * t), 3.0 * t); },
       [](double t) {
         // Rounded ends: a hemisphere of radius 0.2 (arclength 0.2, about 0.0105 in t) at
         // each end, so the medial axis ends on the helix.
         const double u = std::min(t, 1.0 - t) / 0.0105;
         return u >= 1.0 ? 0.2 : 0.2 * std::sqrt(std::max(0.0, 1.0 - (1.0 - u) * (1.0 - u)));
       },
       false, 0},
      {"varying",
       [pi](double t) {
         const double a = 2 * pi * t;
         return Vec3(1.4 * std::cos(a), 0.9 * std::sin(a), 0.25 * std::sin(2 * a));
       },
       [pi](double t) { return 0.22 + 0.1 * std::sin(3 * 2 * pi * t); }, true, 1},
  };
}

/// The tube as a mesh: `n_along` x `n_around` quads.
inline TriMesh axis_tube_mesh(const AxisTube& s, int n_along, int n_around) {
  return tube(s.axis, s.radius, s.closed, n_along, n_around);
}

/// ~3K faces (level 0), ~50K faces (level 1).
inline TriMesh axis_tube_mesh(const AxisTube& s, bool fine) {
  const int along = s.name == "helix" ? (fine ? 500 : 150) : (fine ? 400 : 125);
  const int around = s.name == "helix" ? (fine ? 50 : 10) : (fine ? 64 : 12);
  return axis_tube_mesh(s, along, around);
}

inline double bbox_diagonal(const TriMesh& m) {
  return (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
}

/// Gaussian noise of sigma = fraction x diagonal along the (area-weighted) vertex normals.
inline TriMesh with_normal_noise(const TriMesh& m, double fraction, unsigned seed) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(m.V.rows(), 3);
  for (int f = 0; f < m.n_faces(); ++f) {
    const Vec3 a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), c = m.vertex(m.F(f, 2));
    const Vec3 n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) N.row(m.F(f, k)) += n.transpose();
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, fraction * bbox_diagonal(m));
  TriMesh out = m;
  for (int v = 0; v < m.n_vertices(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) out.V.row(v) += g(rng) * N.row(v) / len;
  }
  return out;
}

/// Distance from p to the polyline of the axis sampled with `n` segments.
inline double distance_to_axis(const AxisTube& s, const Vec3& p, int n = 4000) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Vec3 a = s.axis(static_cast<double>(i) / n), b = s.axis(static_cast<double>(i + 1) / n);
    const Vec3 ab = b - a;
    const double t = std::clamp(ab.dot(p - a) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

}  // namespace polyskel::test
