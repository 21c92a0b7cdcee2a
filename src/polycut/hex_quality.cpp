// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/hex_quality.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <tuple>
#include <vector>

#include "polycut/detail/triangle_bvh.h"

namespace polyskel::polycut {

namespace {
// For corner c, the three neighbours (a, b, d) giving right-handed edges in a positive hex.
constexpr std::array<std::array<int, 3>, 8> kCornerEdges = {
    {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}}};
}  // namespace

double hex_scaled_jacobian(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 8>& H, Eigen::Index h) {
  double worst = 1.0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 x = V.row(H(h, c)).transpose();
    const auto& n = kCornerEdges[static_cast<size_t>(c)];
    const Vec3 e1 = V.row(H(h, n[0])).transpose() - x;
    const Vec3 e2 = V.row(H(h, n[1])).transpose() - x;
    const Vec3 e3 = V.row(H(h, n[2])).transpose() - x;
    const double denominator = e1.norm() * e2.norm() * e3.norm();
    const double value = denominator > 0.0 ? e1.dot(e2.cross(e3)) / denominator : -1.0;
    worst = std::min(worst, value);
  }
  return worst;
}

Eigen::VectorXd hex_scaled_jacobians(const HexMesh& mesh) {
  Eigen::VectorXd sj(mesh.H.rows());
  tbb::parallel_for(Eigen::Index{0}, mesh.H.rows(), [&](Eigen::Index h) { sj(h) = hex_scaled_jacobian(mesh.V, mesh.H, h); });
  return sj;
}

ScaledJacobianStats scaled_jacobian_stats(const Eigen::VectorXd& sj) {
  ScaledJacobianStats stats;
  if (sj.size() == 0) return stats;
  stats.min = sj.minCoeff();
  stats.mean = sj.mean();
  stats.n_inverted = static_cast<int>((sj.array() <= 0.0).count());
  std::vector<double> sorted(sj.data(), sj.data() + sj.size());
  std::sort(sorted.begin(), sorted.end());
  // Linear interpolation between order statistics (numpy's default quantile).
  const double position = 0.01 * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  stats.p01 = sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
  return stats;
}

namespace {

/// Vertices, edge midpoints and centroids of triangles (V, F).
std::vector<Vec3> samples(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  std::vector<Vec3> out;
  out.reserve(static_cast<size_t>(V.rows() + 4 * F.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) out.emplace_back(V.row(v).transpose());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(), c = V.row(F(f, 2)).transpose();
    out.emplace_back((a + b + c) / 3.0);
    out.emplace_back(0.5 * (a + b));
    out.emplace_back(0.5 * (b + c));
    out.emplace_back(0.5 * (c + a));
  }
  return out;
}

std::pair<double, double> max_and_mean_distance(const std::vector<Vec3>& points, const detail::TriangleBvh& bvh) {
  std::vector<double> d(points.size());
  tbb::parallel_for(size_t{0}, points.size(), [&](size_t i) { d[i] = bvh.distance(points[i]); });
  double max = 0.0, sum = 0.0;
  for (double x : d) {
    max = std::max(max, x);
    sum += x;
  }
  return {max, points.empty() ? 0.0 : sum / static_cast<double>(points.size())};
}

}  // namespace

HausdorffDistance hausdorff_distance(const TriMesh& surface, const Eigen::MatrixX3d& V,
                                     const Eigen::Matrix<int, Eigen::Dynamic, 4>& boundary) {
  Eigen::MatrixX3i quad_triangles(2 * boundary.rows(), 3);
  for (Eigen::Index q = 0; q < boundary.rows(); ++q) {
    quad_triangles.row(2 * q) << boundary(q, 0), boundary(q, 1), boundary(q, 2);
    quad_triangles.row(2 * q + 1) << boundary(q, 0), boundary(q, 2), boundary(q, 3);
  }
  // Only the vertices used by the boundary.
  std::vector<int> used(static_cast<size_t>(V.rows()), -1);
  int n_used = 0;
  for (Eigen::Index k = 0; k < quad_triangles.size(); ++k) {
    int& u = used[static_cast<size_t>(quad_triangles.data()[k])];
    if (u < 0) u = n_used++;
  }
  Eigen::MatrixX3d BV(n_used, 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (used[static_cast<size_t>(v)] >= 0) BV.row(used[static_cast<size_t>(v)]) = V.row(v);
  for (Eigen::Index k = 0; k < quad_triangles.size(); ++k)
    quad_triangles.data()[k] = used[static_cast<size_t>(quad_triangles.data()[k])];

  HausdorffDistance result;
  const detail::TriangleBvh boundary_bvh(BV, quad_triangles);
  const detail::TriangleBvh surface_bvh(surface.V, surface.F);
  result.surface_to_boundary = max_and_mean_distance(samples(surface.V, surface.F), boundary_bvh).first;
  const std::vector<Vec3> boundary_samples = samples(BV, quad_triangles);  // the vertices first
  std::tie(result.boundary_to_surface, result.mean_boundary_to_surface) = max_and_mean_distance(boundary_samples, surface_bvh);
  result.boundary_vertices_to_surface =
      max_and_mean_distance({boundary_samples.begin(), boundary_samples.begin() + n_used}, surface_bvh).first;
  return result;
}

}  // namespace polyskel::polycut
