// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/tet_untangling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::polycut::detail {

namespace {

using Tets = Eigen::Matrix<int, Eigen::Dynamic, 4>;

/// Even permutations of a tet that bring corner k first (orientation preserved).
constexpr std::array<std::array<int, 4>, 4> kCornerFirst = {{{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}}};

double sigma(const Eigen::MatrixX3d& V, const Tets& T, int t) {
  const Vec3 a = V.row(T(t, 0)).transpose();
  return (Vec3(V.row(T(t, 1)).transpose()) - a).dot((Vec3(V.row(T(t, 2)).transpose()) - a).cross(Vec3(V.row(T(t, 3)).transpose()) - a));
}

struct Star {
  std::vector<int> offsets{0};
  std::vector<std::pair<int, int>> tets;  // (tet, corner of the vertex)
};

Star vertex_stars(const Tets& T, int n_vertices) {
  Star star;
  std::vector<int> count(static_cast<size_t>(n_vertices) + 1, 0);
  for (int t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 4; ++k) ++count[static_cast<size_t>(T(t, k)) + 1];
  for (int v = 0; v < n_vertices; ++v) count[static_cast<size_t>(v) + 1] += count[static_cast<size_t>(v)];
  star.offsets = count;
  star.tets.resize(static_cast<size_t>(T.rows()) * 4);
  std::vector<int> fill = count;
  for (int t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 4; ++k) star.tets[static_cast<size_t>(fill[static_cast<size_t>(T(t, k))]++)] = {t, k};
  return star;
}

/// Energy of the star of one vertex placed at p, and its gradient.
class StarEnergy {
 public:
  StarEnergy(const Eigen::MatrixX3d& V, const Tets& T, const Star& star, int v) : V_(V), T_(T) {
    for (int i = star.offsets[static_cast<size_t>(v)]; i < star.offsets[static_cast<size_t>(v) + 1]; ++i) {
      const auto [t, k] = star.tets[static_cast<size_t>(i)];
      const auto& order = kCornerFirst[static_cast<size_t>(k)];
      std::array<Vec3, 3> others;
      for (int j = 0; j < 3; ++j) others[static_cast<size_t>(j)] = V.row(T(t, order[static_cast<size_t>(j + 1)])).transpose();
      others_.push_back(others);
    }
    double min_sigma = 0.0, mean_abs = 0.0;
    const Vec3 p = V.row(v).transpose();
    for (size_t i = 0; i < others_.size(); ++i) {
      const double s = sigma_at(i, p);
      min_sigma = i == 0 ? s : std::min(min_sigma, s);
      mean_abs += std::abs(s);
    }
    mean_abs /= std::max<size_t>(others_.size(), 1);
    // Escobar et al.: delta only where the star is (nearly) tangled.
    const double epsilon = 1e-2 * mean_abs;
    delta_squared_ = min_sigma < epsilon ? epsilon * (epsilon - min_sigma) : 0.0;
    min_sigma_ = min_sigma;
  }
  [[nodiscard]] double min_sigma() const { return min_sigma_; }
  [[nodiscard]] bool tangled() const { return delta_squared_ > 0.0; }

  /// Energy at p; infinite when delta = 0 and a tet becomes non-positive (barrier).
  double value(const Vec3& p, Vec3* gradient) const {
    double energy = 0.0;
    if (gradient) gradient->setZero();
    for (size_t i = 0; i < others_.size(); ++i) {
      const auto& o = others_[i];
      const double s = sigma_at(i, p);
      const double root = std::sqrt(s * s + 4.0 * delta_squared_);
      const double h = 0.5 * (s + root);
      if (!(h > 0.0)) return std::numeric_limits<double>::infinity();
      double S = 0.0;
      Vec3 dS = Vec3::Zero();
      for (const Vec3& q : o) {
        S += (p - q).squaredNorm();
        dS += 2.0 * (p - q);
      }
      S += (o[0] - o[1]).squaredNorm() + (o[1] - o[2]).squaredNorm() + (o[2] - o[0]).squaredNorm();
      const double h23 = std::cbrt(h * h);
      energy += S / h23;
      if (gradient) {
        const double dh = root > 0.0 ? 0.5 * (1.0 + s / root) : 1.0;
        const Vec3 dsigma = -(o[1] - o[0]).cross(o[2] - o[0]);
        *gradient += dS / h23 - (2.0 / 3.0) * S / (h23 * h) * dh * dsigma;
      }
    }
    return energy;
  }

 private:
  [[nodiscard]] double sigma_at(size_t i, const Vec3& p) const {
    const auto& o = others_[i];
    return (o[0] - p).dot((o[1] - o[0]).cross(o[2] - o[0]));
  }
  const Eigen::MatrixX3d& V_;
  const Tets& T_;
  std::vector<std::array<Vec3, 3>> others_;
  double delta_squared_ = 0.0;
  double min_sigma_ = 0.0;
};

/// A few steps of gradient descent with backtracking on the star energy of v.
void relax_vertex(Eigen::MatrixX3d& V, const Tets& T, const Star& star, int v) {
  for (int step = 0; step < 8; ++step) {
    const StarEnergy energy(V, T, star, v);
    Vec3 p = V.row(v).transpose();
    Vec3 gradient;
    const double e0 = energy.value(p, &gradient);
    const double g2 = gradient.squaredNorm();
    if (!(g2 > 0.0) || !std::isfinite(e0)) return;
    // Initial step: move about one tenth of the star size.
    double scale = 0.0;
    for (int i = star.offsets[static_cast<size_t>(v)]; i < star.offsets[static_cast<size_t>(v) + 1]; ++i)
      for (int k = 0; k < 4; ++k)
        scale = std::max(scale, (V.row(T(star.tets[static_cast<size_t>(i)].first, k)) - V.row(v)).norm());
    double alpha = 0.1 * scale / std::sqrt(g2);
    bool moved = false;
    for (int trial = 0; trial < 30; ++trial, alpha *= 0.5) {
      const Vec3 candidate = p - alpha * gradient;
      if (energy.value(candidate, nullptr) < e0 - 1e-4 * alpha * g2) {
        V.row(v) = candidate.transpose();
        moved = true;
        break;
      }
    }
    if (!moved) return;
  }
}

}  // namespace

UntangleStats untangle_free_vertices(const Tets& T, int n_fixed, Eigen::MatrixX3d& V, int max_sweeps, int patience) {
  UntangleStats stats;
  const auto n_vertices = static_cast<int>(V.rows());
  auto inverted_tets = [&] {
    std::vector<int> inverted;
    for (int t = 0; t < T.rows(); ++t)
      if (sigma(V, T, t) <= 0.0) inverted.push_back(t);
    return inverted;
  };
  std::vector<int> inverted = inverted_tets();
  stats.n_inverted_before = static_cast<int>(inverted.size());
  auto movable = [&](const std::vector<int>& tets) {
    int n = 0;
    for (int t : tets) n += T.row(t).maxCoeff() >= n_fixed ? 1 : 0;
    return n;
  };
  if (movable(inverted) == 0) {
    stats.n_inverted_after = stats.n_inverted_before;
    return stats;  // nothing a free vertex could fix
  }
  const Star star = vertex_stars(T, n_vertices);
  std::vector<char> active(static_cast<size_t>(n_vertices), 0);
  // The free vertices of the inverted tets, grown by one ring every few sweeps that do not succeed.
  for (int t : inverted)
    for (int k = 0; k < 4; ++k) active[static_cast<size_t>(T(t, k))] = 1;
  int best = static_cast<int>(inverted.size()), since_best = 0;
  for (stats.n_sweeps = 0; stats.n_sweeps < max_sweeps && movable(inverted) > 0 && since_best < patience;
       ++stats.n_sweeps) {
    if (stats.n_sweeps > 0 && stats.n_sweeps % 4 == 0) {
      std::vector<char> grown = active;
      for (int t = 0; t < T.rows(); ++t) {
        bool touches = false;
        for (int k = 0; k < 4; ++k) touches = touches || active[static_cast<size_t>(T(t, k))] != 0;
        if (touches)
          for (int k = 0; k < 4; ++k) grown[static_cast<size_t>(T(t, k))] = 1;
      }
      active.swap(grown);
    }
    for (int v = n_fixed; v < n_vertices; ++v)
      if (active[static_cast<size_t>(v)] != 0) relax_vertex(V, T, star, v);
    inverted = inverted_tets();
    if (static_cast<int>(inverted.size()) < best) {
      best = static_cast<int>(inverted.size());
      since_best = 0;
    } else {
      ++since_best;
    }
  }
  stats.n_inverted_after = static_cast<int>(inverted.size());
  return stats;
}

}  // namespace polyskel::polycut::detail
