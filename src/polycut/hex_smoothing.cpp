// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/hex_smoothing.h"

#include <array>
#include <cmath>
#include <vector>

#include "polycut/detail/foldover_free_map.h"
#include "polyskel/core/log.h"
#include "polyskel/polycut/hex_quality.h"

namespace polyskel::polycut {

namespace {

/// The three edge neighbours of each hex corner, right-handed (VTK/MEDIT order, as hex_quality).
constexpr std::array<std::array<int, 3>, 8> kCornerNeighbours = {
    {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}}};

double hex_volume_estimate(const HexMesh& hexes, int h) {
  // Mean of the corner determinants: exact for parallelepipeds.
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    const auto& n = kCornerNeighbours[static_cast<size_t>(c)];
    const Vec3 o = hexes.V.row(hexes.H(h, c)).transpose();
    const Vec3 e1 = hexes.V.row(hexes.H(h, n[0])).transpose() - o, e2 = hexes.V.row(hexes.H(h, n[1])).transpose() - o,
               e3 = hexes.V.row(hexes.H(h, n[2])).transpose() - o;
    sum += e1.dot(e2.cross(e3));
  }
  return sum / 8.0;
}

}  // namespace

HexSmoothingStats smooth_hex_mesh(HexMesh& hexes, const QuadMatrix& boundary_quads, const HexSmoothingOptions& options) {
  HexSmoothingStats stats;
  if (!options.enabled || hexes.H.rows() == 0) return stats;
  Eigen::Matrix<char, Eigen::Dynamic, 3> free_mask = Eigen::Matrix<char, Eigen::Dynamic, 3>::Ones(hexes.V.rows(), 3);
  for (Eigen::Index q = 0; q < boundary_quads.rows(); ++q)
    for (int c = 0; c < 4; ++c) free_mask.row(boundary_quads(q, c)).setZero();
  // The region: poor hexes grown by `rings` rings (hexes sharing a vertex).
  const Eigen::VectorXd quality = hex_scaled_jacobians(hexes);
  std::vector<char> in_region(static_cast<size_t>(hexes.V.rows()), 0);
  for (int h = 0; h < hexes.H.rows(); ++h)
    if (quality(h) < options.quality_threshold)
      for (int c = 0; c < 8; ++c) in_region[static_cast<size_t>(hexes.H(h, c))] = 1;
  for (int ring = 0; ring < options.rings; ++ring) {
    std::vector<char> grown = in_region;
    for (int h = 0; h < hexes.H.rows(); ++h) {
      bool touches = false;
      for (int c = 0; c < 8; ++c) touches = touches || in_region[static_cast<size_t>(hexes.H(h, c))] != 0;
      if (touches)
        for (int c = 0; c < 8; ++c) grown[static_cast<size_t>(hexes.H(h, c))] = 1;
    }
    in_region.swap(grown);
  }
  for (Eigen::Index v = 0; v < free_mask.rows(); ++v) {
    if (!in_region[static_cast<size_t>(v)]) free_mask.row(v).setZero();
    stats.n_free_vertices += free_mask(v, 0);
  }
  double volume = 0.0;
  for (int h = 0; h < hexes.H.rows(); ++h) volume += hex_volume_estimate(hexes, h);
  const double size = std::cbrt(std::abs(volume) / static_cast<double>(hexes.H.rows()));
  std::vector<detail::MapSimplex<3>> simplices;
  simplices.reserve(static_cast<size_t>(hexes.H.rows()) * 8);
  for (int h = 0; h < hexes.H.rows(); ++h)
    for (int c = 0; c < 8; ++c) {
      detail::MapSimplex<3> simplex;
      simplex.vertices = {hexes.H(h, c), hexes.H(h, kCornerNeighbours[static_cast<size_t>(c)][0]),
                          hexes.H(h, kCornerNeighbours[static_cast<size_t>(c)][1]),
                          hexes.H(h, kCornerNeighbours[static_cast<size_t>(c)][2])};
      simplex.axes = {0, 1, 2};
      bool has_free = false;
      for (int v : simplex.vertices) has_free = has_free || free_mask(v, 0) != 0;
      if (!has_free) continue;
      detail::set_reference<3>(simplex, size * Eigen::Matrix3d::Identity());
      simplices.push_back(simplex);
    }
  if (stats.n_free_vertices == 0) return stats;
  Eigen::MatrixX3d V = hexes.V;
  const detail::FoldoverFreeStats result = detail::optimise_foldover_free(simplices, free_mask, V, options.energy);
  stats.n_inverted_corners_before = result.n_inverted_before;
  stats.n_inverted_corners_after = result.n_inverted_after;
  // Never worse: keep the smoothed mesh unless it has more inverted corners.
  if (result.n_inverted_after <= result.n_inverted_before) hexes.V = V;
  logger().debug("hex smoothing: {} free vertices, inverted corners {} -> {}, {} outer iterations, {} evaluations",
                 stats.n_free_vertices, result.n_inverted_before, result.n_inverted_after, result.n_outer_iterations,
                 result.n_evaluations);
  return stats;
}

}  // namespace polyskel::polycut
