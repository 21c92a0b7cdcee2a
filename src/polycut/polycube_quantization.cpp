// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_quantization.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "polycut/detail/tet_untangling.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"

namespace polyskel::polycut {

void PolycubeQuantizationOptions::validate() const {
  if (!(hex_size >= 0.0) || !std::isfinite(hex_size))
    throw InvalidInputError("PolycubeQuantizationOptions.hex_size must be >= 0 (0 = from target_hex_count)");
  if (target_hex_count < 1) throw InvalidInputError("PolycubeQuantizationOptions.target_hex_count must be >= 1");
  if (max_untangle_sweeps < 0) throw InvalidInputError("PolycubeQuantizationOptions.max_untangle_sweeps must be >= 0");
}

namespace {

/// f_a: piecewise linear through (x[i], q[i]), slope 1/H outside; exactly q[i] at x[i].
double remap(double value, const std::vector<double>& x, const std::vector<int>& q, double h) {
  if (x.empty()) return value / h;
  if (value <= x.front()) return q.front() + (value - x.front()) / h;
  if (value >= x.back()) return q.back() + (value - x.back()) / h;
  const auto it = std::upper_bound(x.begin(), x.end(), value);
  const auto i = static_cast<size_t>(it - x.begin());  // x[i-1] <= value < x[i]
  if (value == x[i - 1]) return q[i - 1];
  const double t = (value - x[i - 1]) / (x[i] - x[i - 1]);
  return q[i - 1] + t * (q[i] - q[i - 1]);
}

/// f_a^-1: piecewise linear through (q[i], x[i]), slope H outside; exactly x[i] at q[i].
double unmap(double g, const std::vector<double>& x, const std::vector<int>& q, double h) {
  if (x.empty()) return g * h;
  if (g <= q.front()) return x.front() + (g - q.front()) * h;
  if (g >= q.back()) return x.back() + (g - q.back()) * h;
  const auto it = std::upper_bound(q.begin(), q.end(), g);
  const auto i = static_cast<size_t>(it - q.begin());  // q[i-1] <= g < q[i]
  if (g == q[i - 1]) return x[i - 1];
  const double t = (g - q[i - 1]) / (q[i] - q[i - 1]);
  return x[i - 1] + t * (x[i] - x[i - 1]);
}

struct Quantized {
  std::array<std::vector<int>, 3> q;
  int n_shifted = 0;
};

Quantized assign_integers(const std::array<std::vector<double>, 3>& x, double h) {
  Quantized result;
  for (size_t a = 0; a < 3; ++a) {
    auto& q = result.q[a];
    q.resize(x[a].size());
    for (size_t i = 0; i < x[a].size(); ++i) {
      const int rounded = static_cast<int>(std::lround((x[a][i] - x[a].front()) / h));
      q[i] = i == 0 ? 0 : std::max(rounded, q[i - 1] + 1);  // distinct planes stay apart
      if (q[i] != rounded) ++result.n_shifted;
    }
  }
  return result;
}

Eigen::MatrixX3d remap_all(const Eigen::MatrixX3d& V, const std::array<std::vector<double>, 3>& x,
                           const Quantized& quantized, double h) {
  Eigen::MatrixX3d out(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    for (int a = 0; a < 3; ++a)
      out(v, a) = remap(V(v, a), x[static_cast<size_t>(a)], quantized.q[static_cast<size_t>(a)], h);
  return out;
}

double total_volume(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 4>& T) {
  double volume = 0.0;
  for (int t = 0; t < T.rows(); ++t) volume += tet_signed_volume(V, T, t);
  return volume;
}

}  // namespace

Vec3 grid_to_polycube(const PolycubeQuantizationResult& quantized, const Vec3& g) {
  Vec3 p;
  for (size_t a = 0; a < 3; ++a)
    p(static_cast<Eigen::Index>(a)) = unmap(g(static_cast<Eigen::Index>(a)), quantized.plane_coordinates[a],
                                           quantized.grid_coordinates[a], quantized.hex_size);
  return p;
}

Vec3 polycube_to_grid(const PolycubeQuantizationResult& quantized, const Vec3& p) {
  Vec3 g;
  for (size_t a = 0; a < 3; ++a)
    g(static_cast<Eigen::Index>(a)) = remap(p(static_cast<Eigen::Index>(a)), quantized.plane_coordinates[a],
                                           quantized.grid_coordinates[a], quantized.hex_size);
  return g;
}

PolycubeQuantizationResult quantize_polycube(const TetMesh& polycube, const Eigen::MatrixX3i& F,
                                             const Labeling& labeling, const std::vector<PolycubePlane>& planes,
                                             const PolycubeQuantizationOptions& options) {
  options.validate();
  if (labeling.size() != F.rows()) throw InvalidInputError("quantize_polycube: one label per surface triangle needed");
  PolycubeQuantizationResult result;
  auto& x = result.plane_coordinates;
  for (const PolycubePlane& plane : planes) x[static_cast<size_t>(plane.axis)].push_back(plane.coordinate);
  for (auto& coordinates : x) {
    std::sort(coordinates.begin(), coordinates.end());
    coordinates.erase(std::unique(coordinates.begin(), coordinates.end()), coordinates.end());
  }
  const double volume = total_volume(polycube.V, polycube.T);
  if (!(volume > 0.0)) throw InvalidInputError("quantize_polycube: the PolyCube has no positive volume");

  double h = options.hex_size;
  Quantized quantized;
  Eigen::MatrixX3d Q;
  if (h > 0.0) {
    quantized = assign_integers(x, h);
    Q = remap_all(polycube.V, x, quantized, h);
  } else {
    // The hex count is the quantised volume: a few multiplicative corrections from the continuous guess.
    h = std::cbrt(volume / options.target_hex_count);
    for (int iteration = 0; iteration < 8; ++iteration) {
      quantized = assign_integers(x, h);
      Q = remap_all(polycube.V, x, quantized, h);
      const double count = total_volume(Q, polycube.T);
      const double ratio = count / options.target_hex_count;
      if (ratio > 0.9 && ratio < 1.1) break;
      h *= std::cbrt(std::clamp(ratio, 0.125, 8.0));
    }
  }
  result.hex_size = h;
  result.grid_coordinates = quantized.q;
  result.n_planes_shifted = quantized.n_shifted;
  // The offset of each axis (first plane at 0) is kept: grid coordinates relative to it.
  const int n_surface = static_cast<int>(F.maxCoeff()) + 1;
  const detail::UntangleStats untangling = detail::untangle_free_vertices(polycube.T, n_surface, Q, options.max_untangle_sweeps);
  result.n_inverted_tets_before_untangling = untangling.n_inverted_before;
  result.n_inverted_tets = count_inverted_tets(Q, polycube.T);
  result.n_hexes = static_cast<int>(std::lround(total_volume(Q, polycube.T)));
  std::vector<int> flipped;
  for (int f = 0; f < F.rows(); ++f) {
    const Vec3 a = Q.row(F(f, 0)).transpose();
    const Vec3 n = (Vec3(Q.row(F(f, 1)).transpose()) - a).cross(Vec3(Q.row(F(f, 2)).transpose()) - a);
    if (!(n.dot(label_direction(labeling(f))) > 0.0)) flipped.push_back(f);
  }
  result.n_flipped_faces = static_cast<int>(flipped.size());
  result.flipped_triangles.resize(static_cast<Eigen::Index>(flipped.size()), 3);
  for (size_t i = 0; i < flipped.size(); ++i) result.flipped_triangles.row(static_cast<Eigen::Index>(i)) = F.row(flipped[i]);
  result.V = std::move(Q);
  logger().debug("quantisation: H = {:.4g}, {} hexes, {} planes shifted, inverted tets {} -> {}, {} flipped faces",
                 h, result.n_hexes, result.n_planes_shifted, result.n_inverted_tets_before_untangling,
                 result.n_inverted_tets, result.n_flipped_faces);
  return result;
}

}  // namespace polyskel::polycut
