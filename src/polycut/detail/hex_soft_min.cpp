// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/hex_soft_min.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <unordered_map>

namespace polyskel::polycut::detail {

namespace {

/// The three edge neighbours of each hex corner, right-handed (VTK/MEDIT order, as hex_quality).
constexpr std::array<std::array<int, 3>, 8> kCornerNeighbours = {
    {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}}};

/// Weight of the barrier keeping each coordinate within its reach, against soft minima of O(1):
/// small, so it only pulls the coordinates no worst corner needs back to the start.
constexpr double kReachBarrierWeight = 1e-3;

/// Scaled Jacobian of one corner, det[e1, e2, e3] / (|e1| |e2| |e3|), and its gradient with
/// respect to the corner and its three neighbours (columns 0..3); false on a zero-length edge.
bool corner_scaled_jacobian(const Eigen::MatrixX3d& V, const int* hex, int corner, double& value,
                            Eigen::Matrix<double, 3, 4>* gradient) {
  const auto& n = kCornerNeighbours[static_cast<size_t>(corner)];
  const Vec3 o = V.row(hex[corner]).transpose();
  const Vec3 e1 = V.row(hex[n[0]]).transpose() - o, e2 = V.row(hex[n[1]]).transpose() - o,
             e3 = V.row(hex[n[2]]).transpose() - o;
  const double l1 = e1.squaredNorm(), l2 = e2.squaredNorm(), l3 = e3.squaredNorm();
  if (!(l1 > 0.0 && l2 > 0.0 && l3 > 0.0)) return false;
  const double lengths = std::sqrt(l1 * l2 * l3);
  const Vec3 c23 = e2.cross(e3);
  value = e1.dot(c23) / lengths;
  if (gradient != nullptr) {
    // d(det / L) = (cofactor column) / L - value * e_k / |e_k|^2 for each edge e_k.
    const Vec3 g1 = c23 / lengths - value * e1 / l1;
    const Vec3 g2 = e3.cross(e1) / lengths - value * e2 / l2;
    const Vec3 g3 = e1.cross(e2) / lengths - value * e3 / l3;
    gradient->col(0) = -(g1 + g2 + g3);
    gradient->col(1) = g1;
    gradient->col(2) = g2;
    gradient->col(3) = g3;
  }
  return true;
}

/// The patch energy: minus the soft minimum of the corner scaled Jacobians, plus the reach barrier.
class SoftMinEnergy {
 public:
  SoftMinEnergy(Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 8>& H, const std::vector<int>& hexes,
                const std::vector<PatchVertex>& patch)
      : V_(V), hexes_(hexes), patch_(patch), start_(patch.size(), Vec3::Zero()) {
    int n = 0;
    for (size_t i = 0; i < patch.size(); ++i) {
      start_[i] = V.row(patch[i].vertex).transpose();
      local_of_[patch[i].vertex] = static_cast<int>(i);
      first_variable_.push_back(n);
      n += static_cast<int>(patch[i].directions.rows());
      for (Eigen::Index k = 0; k < patch[i].directions.rows(); ++k) reach_.push_back(patch[i].reach);
    }
    n_variables_ = n;
    // The hexes' corners contiguous (H is column-major), and for each corner's four vertices
    // their patch index (-1: fixed), once: the gradient gather below runs at every evaluation.
    hex_vertices_.resize(8 * hexes.size());
    corner_slots_.resize(8 * hexes.size());
    for (size_t h = 0; h < hexes.size(); ++h)
      for (int c = 0; c < 8; ++c) {
        const size_t i = 8 * h + static_cast<size_t>(c);
        hex_vertices_[i] = H(hexes[h], c);
        const auto& nb = kCornerNeighbours[static_cast<size_t>(c)];
        const std::array<int, 4> corner_vertices{H(hexes[h], c), H(hexes[h], nb[0]), H(hexes[h], nb[1]), H(hexes[h], nb[2])};
        for (size_t k = 0; k < 4; ++k) {
          const auto it = local_of_.find(corner_vertices[k]);
          corner_slots_[i][k] = it == local_of_.end() ? -1 : it->second;
        }
      }
  }

  [[nodiscard]] int n_variables() const { return n_variables_; }

  /// Puts the patch at x (V is updated).
  void set(const Eigen::VectorXd& x) {
    for (size_t i = 0; i < patch_.size(); ++i) {
      Vec3 p = start_[i];
      for (Eigen::Index k = 0; k < patch_[i].directions.rows(); ++k)
        p += patch_[i].length * x(first_variable_[i] + k) * patch_[i].directions.row(k).transpose();
      V_.row(patch_[i].vertex) = (patch_[i].place ? patch_[i].place(p) : p).transpose();
    }
  }

  /// Energy at x (V left at x), its gradient, and the true smallest corner value; infinite outside
  /// the reach or on a zero-length edge.
  double evaluate(const Eigen::VectorXd& x, double beta, Eigen::VectorXd& gradient, double& smallest) {
    for (Eigen::Index k = 0; k < x.size(); ++k)
      if (!(std::abs(x(k)) < reach_[static_cast<size_t>(k)])) return std::numeric_limits<double>::infinity();
    set(x);
    values_.resize(8 * hexes_.size());
    gradients_.resize(8 * hexes_.size());
    smallest = std::numeric_limits<double>::infinity();
    for (size_t h = 0; h < hexes_.size(); ++h) {
      const int* hex = &hex_vertices_[8 * h];
      for (int c = 0; c < 8; ++c) {
        const size_t i = 8 * h + static_cast<size_t>(c);
        if (!corner_scaled_jacobian(V_, hex, c, values_[i], &gradients_[i])) return std::numeric_limits<double>::infinity();
        smallest = std::min(smallest, values_[i]);
      }
    }
    double sum = 0.0;
    for (double& s : values_) {
      s = std::exp(-beta * (s - smallest));  // now the unnormalised weight of the corner
      sum += s;
    }
    const double soft_min = smallest - std::log(sum) / beta;
    gradient.setZero(n_variables_);
    for (size_t h = 0; h < hexes_.size(); ++h)
      for (int c = 0; c < 8; ++c) {
        const size_t i = 8 * h + static_cast<size_t>(c);
        const double w = values_[i] / sum;
        if (w < 1e-300) continue;
        for (size_t k = 0; k < 4; ++k) {
          const int local = corner_slots_[i][k];
          if (local < 0) continue;
          const PatchVertex& pv = patch_[static_cast<size_t>(local)];
          const Vec3 g = -w * gradients_[i].col(static_cast<Eigen::Index>(k));  // minus: the energy is -soft_min
          for (Eigen::Index d = 0; d < pv.directions.rows(); ++d)
            gradient(first_variable_[static_cast<size_t>(local)] + d) += pv.length * pv.directions.row(d).dot(g);
        }
      }
    double barrier = 0.0;
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      const double reach = reach_[static_cast<size_t>(k)], u = x(k) / reach, room = 1.0 - u * u;
      barrier -= std::log(room);
      gradient(k) += kReachBarrierWeight * 2.0 * u / (reach * room);
    }
    return -soft_min + kReachBarrierWeight * barrier;
  }

 private:
  Eigen::MatrixX3d& V_;
  const std::vector<int>& hexes_;
  const std::vector<PatchVertex>& patch_;
  std::vector<double> reach_;  // per variable
  std::vector<Vec3> start_;
  std::unordered_map<int, int> local_of_;
  std::vector<int> hex_vertices_;                 ///< 8 per hex, in corner order
  std::vector<std::array<int, 4>> corner_slots_;  ///< per corner: patch index of its 4 vertices, or -1
  std::vector<int> first_variable_;
  int n_variables_ = 0;
  std::vector<double> values_;
  std::vector<Eigen::Matrix<double, 3, 4>> gradients_;
};

}  // namespace

double smallest_scaled_jacobian(const Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 8>& H,
                                const std::vector<int>& hexes) {
  double smallest = std::numeric_limits<double>::infinity();
  for (int h : hexes) {
    std::array<int, 8> hex{};
    for (int c = 0; c < 8; ++c) hex[static_cast<size_t>(c)] = H(h, c);
    for (int c = 0; c < 8; ++c) {
      double value = -1.0;
      if (!corner_scaled_jacobian(V, hex.data(), c, value, nullptr)) value = -1.0;
      smallest = std::min(smallest, value);
    }
  }
  return smallest;
}

double maximise_soft_min_scaled_jacobian(Eigen::MatrixX3d& V, const Eigen::Matrix<int, Eigen::Dynamic, 8>& H,
                                         const std::vector<int>& hexes, const std::vector<PatchVertex>& patch,
                                         const SoftMinOptions& options) {
  SoftMinEnergy energy(V, H, hexes, patch);
  const int n = energy.n_variables();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), best_x = x, g(n), g_new(n), x_new(n);
  double best = smallest_scaled_jacobian(V, H, hexes);
  if (n == 0) return best;
  for (double beta : options.sharpness) {
    double smallest = 0.0;
    double f = energy.evaluate(x, beta, g, smallest);
    if (!std::isfinite(f)) break;
    struct Pair {
      Eigen::VectorXd s, y;
      double ys;
    };
    std::deque<Pair> history;
    for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
      // L-BFGS two-loop recursion (memory 8); without curvature yet, a first step of 0.05 lengths.
      Eigen::VectorXd d = -g;
      std::vector<double> alpha(history.size());
      for (size_t i = history.size(); i-- > 0;) {
        alpha[i] = history[i].s.dot(d) / history[i].ys;
        d -= alpha[i] * history[i].y;
      }
      if (!history.empty()) {
        d *= history.back().ys / history.back().y.squaredNorm();
      } else {
        const double largest = g.cwiseAbs().maxCoeff();
        if (!(largest > 0.0)) break;
        d *= 0.05 / largest;
      }
      for (size_t i = 0; i < history.size(); ++i) d += history[i].s * (alpha[i] - history[i].y.dot(d) / history[i].ys);
      double slope = g.dot(d);
      if (!(slope < 0.0)) {
        history.clear();
        d = -g * (0.05 / std::max(g.cwiseAbs().maxCoeff(), 1e-300));
        slope = g.dot(d);
      }
      double step = 1.0, f_new = std::numeric_limits<double>::infinity(), smallest_new = 0.0;
      bool accepted = false;
      for (int trial = 0; trial < 30 && !accepted; ++trial, step *= 0.5) {
        x_new = x + step * d;
        f_new = energy.evaluate(x_new, beta, g_new, smallest_new);
        accepted = std::isfinite(f_new) && f_new <= f + 1e-4 * step * slope;
      }
      if (!accepted) break;
      Eigen::VectorXd s = x_new - x, y = g_new - g;
      const double ys = y.dot(s);
      if (ys > 1e-16 * s.norm() * y.norm()) {
        history.push_back({std::move(s), std::move(y), ys});
        if (history.size() > 8) history.pop_front();
      }
      const double change = f - f_new;
      x.swap(x_new);
      g.swap(g_new);
      f = f_new;
      if (smallest_new > best) {
        best = smallest_new;
        best_x = x;
      }
      if (change <= 1e-12 * std::max(1.0, std::abs(f))) break;
    }
  }
  energy.set(best_x);
  return best;
}

}  // namespace polyskel::polycut::detail
