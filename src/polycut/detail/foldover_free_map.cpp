// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/foldover_free_map.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "polyskel/core/log.h"

namespace polyskel::polycut::detail {

namespace {

/// chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2 without cancellation for D < 0, and d chi / d D.
std::pair<double, double> chi(double det, double eps) {
  const double root = std::sqrt(eps * eps + det * det);
  const double value = det >= 0.0 ? 0.5 * (det + root) : 0.5 * eps * eps / (root - det);
  return {value, root > 0.0 ? value / root : 0.5};
}

/// c^(-2/3), the shape term's chi^(-2/d) in 3D, for c > 0: Newton's iteration for the reciprocal
/// cube root y (y <- y (4 - c y^3) / 3, the error squares each step) from an estimate read off
/// the exponent bits (within 3.5%), with the last step in the corrected form y + y (1 - c y^3) / 3;
/// within 2 ulp of 1 / cbrt(c^2), about half its cost (the libm cbrt, with its frexp and scalbn,
/// was 17% of the bunny's CPU time). Subnormal, infinite or NaN c go to the libm expression.
double inverse_cbrt_squared(double c) {
  if (!(c >= std::numeric_limits<double>::min() && c <= std::numeric_limits<double>::max()))
    return 1.0 / std::cbrt(c * c);
  // The exponent of c^(-1/3) is minus a third of c's: bits(y) ~ 4/3 bits(1) - bits(c) / 3.
  double y = std::bit_cast<double>(UINT64_C(0x553EF0FF289DD796) - std::bit_cast<std::uint64_t>(c) / 3);
  for (int step = 0; step < 3; ++step) y *= (4.0 - c * y * y * y) * (1.0 / 3.0);
  y += y * (1.0 - c * y * y * y) * (1.0 / 3.0);
  return y * y;
}

/// Derivative of det J with respect to J (the cofactor matrix).
Eigen::Matrix2d cofactor(const Eigen::Matrix2d& J) {
  Eigen::Matrix2d C;
  C << J(1, 1), -J(1, 0), -J(0, 1), J(0, 0);
  return C;
}
Eigen::Matrix3d cofactor(const Eigen::Matrix3d& J) {
  Eigen::Matrix3d C;
  C.col(0) = J.col(1).cross(J.col(2));
  C.col(1) = J.col(2).cross(J.col(0));
  C.col(2) = J.col(0).cross(J.col(1));
  return C;
}

/// 63-bit Morton (Z-order) code of p in the box [lo, lo + extent]: 21 bits per coordinate,
/// interleaved, so points near each other in space mostly get codes near each other.
std::uint64_t morton_code(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& extent) {
  std::uint64_t code = 0;
  std::array<std::uint64_t, 3> cell{};
  for (int a = 0; a < 3; ++a) {
    const double t = extent(a) > 0.0 ? (p(a) - lo(a)) / extent(a) : 0.0;
    cell[static_cast<size_t>(a)] = static_cast<std::uint64_t>(std::clamp(t, 0.0, 1.0) * double((1u << 21) - 1));
  }
  for (int bit = 20; bit >= 0; --bit)
    for (int a = 0; a < 3; ++a) code = code << 1 | (cell[static_cast<size_t>(a)] >> bit & 1u);
  return code;
}

/// The simplices along a Morton curve through their centroids at X, their vertices renumbered
/// 0.. in order of first use (`vertex_of_local`: the row of X of each). The corners a simplex
/// reads and the gradient slots summed per unknown are then near each other in memory; in
/// TetGen's order a tet's vertex indices spanned 8000 and a vertex's tets 90K of the bunny's
/// 116K (the loads of the corners and the gather were cache misses, ~30% of its CPU time).
template <int D>
std::vector<MapSimplex<D>> in_spatial_order(const std::vector<MapSimplex<D>>& simplices, const Eigen::MatrixX3d& X,
                                            std::vector<int>& vertex_of_local) {
  std::vector<Eigen::Vector3d> centroid(simplices.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (size_t s = 0; s < simplices.size(); ++s) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : simplices[s].vertices) c += X.row(v).transpose();
    centroid[s] = c / double(D + 1);
    if (centroid[s].allFinite()) {
      lo = lo.cwiseMin(centroid[s]);
      hi = hi.cwiseMax(centroid[s]);
    }
  }
  std::vector<std::pair<std::uint64_t, size_t>> order(simplices.size());
  for (size_t s = 0; s < simplices.size(); ++s)
    order[s] = {centroid[s].allFinite() ? morton_code(centroid[s], lo, hi - lo) : 0, s};
  std::sort(order.begin(), order.end());  // ties in input order: deterministic
  std::vector<int> local_of_vertex(static_cast<size_t>(X.rows()), -1);
  vertex_of_local.clear();
  std::vector<MapSimplex<D>> ordered;
  ordered.reserve(simplices.size());
  for (const auto& [code, s] : order) {
    MapSimplex<D> simplex = simplices[s];
    for (int& v : simplex.vertices) {
      int& local = local_of_vertex[static_cast<size_t>(v)];
      if (local < 0) {
        local = static_cast<int>(vertex_of_local.size());
        vertex_of_local.push_back(v);
      }
      v = local;
    }
    ordered.push_back(simplex);
  }
  return ordered;
}

template <int D>
class MapEnergy {
 public:
  using Matrix = Eigen::Matrix<double, D, D>;

  MapEnergy(const std::vector<MapSimplex<D>>& simplices, const Eigen::Matrix<char, Eigen::Dynamic, 3>& free_mask,
            Eigen::MatrixX3d& X, double theta)
      : simplices_(in_spatial_order(simplices, X, vertex_of_local_)), X_(X), theta_(theta) {
    const size_t n_local = vertex_of_local_.size();
    positions_.resize(3 * n_local);
    std::vector<int> local_of_vertex(static_cast<size_t>(X.rows()), -1);
    for (size_t l = 0; l < n_local; ++l) {
      const int v = vertex_of_local_[l];
      local_of_vertex[static_cast<size_t>(v)] = static_cast<int>(l);
      for (int a = 0; a < 3; ++a) positions_[3 * l + static_cast<size_t>(a)] = X(v, a);
    }
    // Free entries in X's row order (the order FramedEnergy relies on); each keeps its slot in
    // positions_ (-1: a vertex of no simplex).
    Eigen::MatrixX3i free_index = Eigen::MatrixX3i::Constant(static_cast<Eigen::Index>(n_local), 3, -1);
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      for (int a = 0; a < 3; ++a)
        if (free_mask(v, a) != 0) {
          const int l = local_of_vertex[static_cast<size_t>(v)];
          if (l >= 0) free_index(l, a) = static_cast<int>(entries_.size());
          entries_.emplace_back(static_cast<int>(v), a);
          position_of_entry_.push_back(l < 0 ? -1 : 3 * l + a);
        }
    energy_.resize(simplices_.size());
    det_.resize(simplices_.size());
    gradient_.resize(simplices_.size());
    // Per free entry, the (simplex, corner, row) slots of its gradient: the sum is gathered in
    // parallel over entries, in a fixed order within each (deterministic).
    slot_offsets_.assign(entries_.size() + 1, 0);
    auto for_each_slot = [&](auto&& visit) {
      for (size_t t = 0; t < simplices_.size(); ++t)
        for (int k = 0; k <= D; ++k)
          for (int r = 0; r < D; ++r) {
            const int i = free_index(simplices_[t].vertices[static_cast<size_t>(k)], simplices_[t].axes[static_cast<size_t>(r)]);
            if (i >= 0) visit(i, static_cast<int>(t) * (D + 1) * D + k * D + r);
          }
    };
    for_each_slot([&](int i, int) { ++slot_offsets_[static_cast<size_t>(i) + 1]; });
    for (size_t i = 1; i < slot_offsets_.size(); ++i) slot_offsets_[i] += slot_offsets_[i - 1];
    slots_.resize(static_cast<size_t>(slot_offsets_.back()));
    std::vector<int> fill(slot_offsets_.begin(), slot_offsets_.end() - 1);
    for_each_slot([&](int i, int slot) { slots_[static_cast<size_t>(fill[static_cast<size_t>(i)]++)] = slot; });
    // The gather visits the entries vertex by vertex in the local (spatial) order: the three axes
    // of a vertex, then its neighbours', read the same simplices' gradients while they are cached.
    gather_order_.resize(entries_.size());
    std::iota(gather_order_.begin(), gather_order_.end(), 0);
    std::stable_sort(gather_order_.begin(), gather_order_.end(), [&](int i, int j) {
      return position_of_entry_[static_cast<size_t>(i)] < position_of_entry_[static_cast<size_t>(j)];
    });
    group_gather_by_vertex();
  }

  [[nodiscard]] int n_free() const { return static_cast<int>(entries_.size()); }
  [[nodiscard]] Eigen::VectorXd get() const {
    Eigen::VectorXd x(n_free());
    for (int i = 0; i < n_free(); ++i) x(i) = X_(entries_[static_cast<size_t>(i)].first, entries_[static_cast<size_t>(i)].second);
    return x;
  }
  void set(const Eigen::VectorXd& x) {
    for (int i = 0; i < n_free(); ++i) {
      const auto [v, a] = entries_[static_cast<size_t>(i)];
      X_(v, a) = x(i);
      if (const int p = position_of_entry_[static_cast<size_t>(i)]; p >= 0) positions_[static_cast<size_t>(p)] = x(i);
    }
  }

  /// Determinants of every simplex's Jacobian at the current X.
  [[nodiscard]] double min_det() {
    tbb::parallel_for(size_t{0}, simplices_.size(), [&](size_t s) { det_[s] = jacobian(simplices_[s]).determinant(); });
    return *std::min_element(det_.begin(), det_.end());
  }
  [[nodiscard]] int n_inverted() {
    (void)min_det();
    return n_inverted_at_last_determinants();
  }
  /// Inverted simplices at the determinants of the last min_det() or evaluate().
  [[nodiscard]] int n_inverted_at_last_determinants() const {
    return static_cast<int>(std::count_if(det_.begin(), det_.end(), [](double d) { return !(d > 0.0); }));
  }

  /// Energy at x (written into X) and its gradient over the free entries.
  double evaluate(const Eigen::VectorXd& x, double eps, Eigen::VectorXd* gradient) {
    set(x);
    ++n_evaluations_;
    tbb::parallel_for(size_t{0}, simplices_.size(), [&](size_t s) { evaluate_simplex(s, eps, gradient != nullptr); });
    double energy = 0.0;
    for (double e : energy_) energy += e;
    if (gradient) {
      gradient->resize(n_free());
      const double* corner_gradients = gradient_.data()->data();
      tbb::parallel_for(0, static_cast<int>(gather_units_.size()), [&](int unit) {
        const auto [i, n_axes] = gather_units_[static_cast<size_t>(unit)];
        const int first = slot_offsets_[static_cast<size_t>(i)], last = slot_offsets_[static_cast<size_t>(i) + 1];
        if (n_axes == 3) {  // the same sums as three single entries, in the same order
          double sum_x = 0.0, sum_y = 0.0, sum_z = 0.0;
          for (int k = first; k < last; ++k) {
            const double* corner = corner_gradients + slots_[static_cast<size_t>(k)];
            sum_x += corner[0];
            sum_y += corner[1];
            sum_z += corner[2];
          }
          (*gradient)(i) = sum_x;
          (*gradient)(i + 1) = sum_y;
          (*gradient)(i + 2) = sum_z;
          return;
        }
        double sum = 0.0;
        for (int k = first; k < last; ++k) sum += corner_gradients[slots_[static_cast<size_t>(k)]];
        (*gradient)(i) = sum;
      });
    }
    return energy;
  }
  [[nodiscard]] int n_evaluations() const { return n_evaluations_; }

 private:
  /// The gather's units in gather order: a vertex whose three axes are free entries i, i + 1,
  /// i + 2 with the same simplex corners (each axis' slot the one after the previous axis') is
  /// summed in one pass over its slots, reading each corner's gradient as three adjacent values
  /// (the volume map and the hex smoothing: one index list read instead of three); any other
  /// entry alone.
  void group_gather_by_vertex() {
    auto slots_follow = [&](int i, int a) {
      const int first = slot_offsets_[static_cast<size_t>(i)], n = slot_offsets_[static_cast<size_t>(i) + 1] - first;
      const int other = slot_offsets_[static_cast<size_t>(i + a)];
      if (slot_offsets_[static_cast<size_t>(i + a) + 1] - other != n) return false;
      for (int k = 0; k < n; ++k)
        if (slots_[static_cast<size_t>(other + k)] != slots_[static_cast<size_t>(first + k)] + a) return false;
      return true;
    };
    for (size_t rank = 0; rank < gather_order_.size();) {
      const int i = gather_order_[rank];
      const int p = position_of_entry_[static_cast<size_t>(i)];
      const bool triple = p >= 0 && p % 3 == 0 && rank + 2 < gather_order_.size() && gather_order_[rank + 1] == i + 1 &&
                          gather_order_[rank + 2] == i + 2 && position_of_entry_[static_cast<size_t>(i) + 1] == p + 1 &&
                          position_of_entry_[static_cast<size_t>(i) + 2] == p + 2 && slots_follow(i, 1) && slots_follow(i, 2);
      gather_units_.emplace_back(i, triple ? 3 : 1);
      rank += triple ? 3 : 1;
    }
  }

  [[nodiscard]] Matrix jacobian(const MapSimplex<D>& simplex) const {
    Matrix E;
    const double* x0 = &positions_[3 * static_cast<size_t>(simplex.vertices[0])];
    for (int k = 0; k < D; ++k) {
      const double* xk = &positions_[3 * static_cast<size_t>(simplex.vertices[static_cast<size_t>(k + 1)])];
      for (int r = 0; r < D; ++r) {
        const auto axis = static_cast<size_t>(simplex.axes[static_cast<size_t>(r)]);
        E(r, k) = xk[axis] - x0[axis];
      }
    }
    return E * simplex.reference_inverse;
  }

  void evaluate_simplex(size_t s, double eps, bool with_gradient) {
    const MapSimplex<D>& simplex = simplices_[s];
    const Matrix J = jacobian(simplex);
    const double det = J.determinant();
    const auto [c, dc] = chi(det, eps);
    const double trace = J.squaredNorm();
    const double shape_scale = D == 2 ? 1.0 / c : inverse_cbrt_squared(c);  // chi^(-2/d)
    const double shape = trace * shape_scale;
    const double volume = (det * det + 1.0) / c;
    det_[s] = det;
    energy_[s] = simplex.weight * ((1.0 - theta_) * shape + theta_ * volume);
    if (!with_gradient) return;
    const Matrix C = cofactor(J);
    const Matrix dJ = (1.0 - theta_) * (2.0 * shape_scale * J - (2.0 / D) * shape / c * dc * C) +
                      theta_ * (2.0 * det / c - (det * det + 1.0) * dc / (c * c)) * C;
    const Matrix G = simplex.weight * dJ * simplex.reference_inverse.transpose();  // d energy / d edge matrix
    CornerGradients& corners = gradient_[s];  // column k: d energy / d corner k, rows = axes
    corners.col(0) = -G.rowwise().sum();
    corners.template rightCols<D>() = G;
  }

  std::vector<int> vertex_of_local_;          // row of X of each local vertex (declared first: set with simplices_)
  const std::vector<MapSimplex<D>> simplices_;  // in spatial order, local vertex ids
  Eigen::MatrixX3d& X_;
  // The local vertices' positions row by row (x, y, z of a vertex adjacent): the simplices read
  // their corners from here, one cache line per corner instead of three.
  std::vector<double> positions_;
  double theta_;
  std::vector<std::pair<int, int>> entries_;  // free (row of X, axis), in X's row order
  std::vector<int> position_of_entry_;         // its index in positions_ (-1: in no simplex)
  std::vector<double> energy_, det_;
  using CornerGradients = Eigen::Matrix<double, D, D + 1>;  // column-major: slot = corner * D + row
  static_assert(sizeof(CornerGradients) == sizeof(double) * D * (D + 1), "corner gradients are addressed as one array");
  std::vector<CornerGradients> gradient_;
  std::vector<int> slot_offsets_, slots_;
  std::vector<int> gather_order_;  // entries by local vertex, then axis
  std::vector<std::pair<int, int>> gather_units_;  // (first entry, 1 or 3 axes), in gather order
  int n_evaluations_ = 0;
};

/// L-BFGS (two-loop recursion) with a backtracking Armijo line search from x, where the energy
/// is f and its gradient g; `step0` is the length of the first step (no curvature information yet).
template <class Energy>
double minimise_lbfgs(Energy& energy, Eigen::VectorXd& x, double f, Eigen::VectorXd g, double eps, int max_iterations,
                      int memory, double step0) {
  // (s, y) pairs with y.s and y.y, computed once when the pair is stored (each iteration reads
  // them for every pair).
  struct Pair {
    Eigen::VectorXd s, y;
    double ys = 0.0, yy = 0.0;
  };
  std::deque<Pair> history;
  Eigen::VectorXd g_new, x_new;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const double g_norm = g.norm();
    if (!(g_norm > 0.0)) break;
    Eigen::VectorXd d = -g;
    std::vector<double> alpha(history.size());
    for (size_t i = history.size(); i-- > 0;) {
      const Pair& p = history[i];
      alpha[i] = p.s.dot(d) / p.ys;
      d -= alpha[i] * p.y;
    }
    if (!history.empty()) {
      d *= history.back().ys / history.back().yy;
    } else {
      d *= step0 / g_norm;
    }
    for (size_t i = 0; i < history.size(); ++i) {
      const Pair& p = history[i];
      d += p.s * (alpha[i] - p.y.dot(d) / p.ys);
    }
    double slope = g.dot(d);
    if (!(slope < 0.0)) {
      history.clear();
      d = -g * (step0 / g_norm);
      slope = g.dot(d);
    }
    double step = 1.0, f_new = std::numeric_limits<double>::infinity();
    bool accepted = false;
    for (int trial = 0; trial < 40; ++trial, step *= 0.5) {
      x_new = x + step * d;
      f_new = energy.evaluate(x_new, eps, &g_new);
      if (std::isfinite(f_new) && f_new <= f + 1e-4 * step * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      energy.set(x);
      break;
    }
    Eigen::VectorXd s = x_new - x, y = g_new - g;
    const double ys = y.dot(s);  // = s.y exactly (the same products, summed in the same order)
    if (ys > 1e-16 * s.norm() * y.norm()) {
      const double yy = y.squaredNorm();
      history.push_back({std::move(s), std::move(y), ys, yy});
      if (static_cast<int>(history.size()) > memory) history.pop_front();
    }
    const double change = f - f_new;
    x.swap(x_new);
    g.swap(g_new);
    f = f_new;
    if (change <= 1e-10 * std::abs(f)) break;
  }
  energy.set(x);
  return f;
}

}  // namespace

Eigen::Matrix2d triangle_in_its_plane(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const double l1 = e1.norm();
  const Eigen::Vector3d x = e1 / l1;
  const Eigen::Vector3d y = e1.cross(e2).cross(e1).normalized();
  Eigen::Matrix2d P;
  P << l1, e2.dot(x), 0.0, e2.dot(y);
  return P;
}

template <int D>
bool set_reference(MapSimplex<D>& simplex, const Eigen::Matrix<double, D, D>& reference_edges) {
  const double det = reference_edges.determinant();
  if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
  simplex.reference_inverse = reference_edges.inverse();
  simplex.weight = std::abs(det) / (D == 2 ? 2.0 : 6.0);
  return simplex.reference_inverse.allFinite();
}

namespace {

/// The unknowns of vertex v in the orthonormal frame R_v (rows = directions): X_v = R_v^T y_v,
/// the entries y_v(j) with a nonzero local mask move, the others keep their value. Wraps the
/// energy over all three coordinates of the vertices that move.
template <int D>
class FramedEnergy {
 public:
  FramedEnergy(MapEnergy<D>& inner, const std::vector<Eigen::Matrix3d>& frames,
               const Eigen::Matrix<char, Eigen::Dynamic, 3>& local_free_mask, const std::vector<Tether>& tethers,
               Eigen::MatrixX3d& X)
      : inner_(inner), frames_(frames), X_(X), tethers_(tethers) {
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      for (int j = 0; j < 3; ++j)
        if (local_free_mask(v, j) != 0) variables_.emplace_back(static_cast<int>(v), j);
    // The inner energy's entries are (vertex, axis) of the moving vertices, in vertex order.
    for (size_t i = 0; i < variables_.size(); ++i)
      if (i == 0 || variables_[i].first != variables_[i - 1].first) vertices_.push_back(variables_[i].first);
    reference_ = X;
    std::vector<int> slot_of_vertex(static_cast<size_t>(X.rows()), -1);
    for (size_t k = 0; k < vertices_.size(); ++k) slot_of_vertex[static_cast<size_t>(vertices_[k])] = static_cast<int>(k);
    for (const Tether& t : tethers_) tether_slots_.push_back(slot_of_vertex[static_cast<size_t>(t.vertex)]);
  }
  [[nodiscard]] int n_free() const { return static_cast<int>(variables_.size()); }
  [[nodiscard]] Eigen::VectorXd get() const {
    Eigen::VectorXd y(n_free());
    for (int i = 0; i < n_free(); ++i) {
      const auto [v, j] = variables_[static_cast<size_t>(i)];
      y(i) = frames_[static_cast<size_t>(v)].row(j).dot(X_.row(v));
    }
    return y;
  }
  void set(const Eigen::VectorXd& y) { inner_.set(positions(y)); }
  [[nodiscard]] double min_det() { return inner_.min_det(); }
  [[nodiscard]] int n_inverted() { return inner_.n_inverted(); }
  [[nodiscard]] int n_inverted_at_last_determinants() const { return inner_.n_inverted_at_last_determinants(); }
  [[nodiscard]] int n_evaluations() const { return inner_.n_evaluations(); }
  double evaluate(const Eigen::VectorXd& y, double eps, Eigen::VectorXd* gradient) {
    const Eigen::VectorXd x = positions(y);
    Eigen::VectorXd g;
    double energy = inner_.evaluate(x, eps, gradient != nullptr ? &g : nullptr);
    for (size_t k = 0; k < tethers_.size(); ++k) {
      const int slot = tether_slots_[k];
      if (slot < 0) continue;  // the vertex does not move
      const Eigen::Vector3d d = x.segment<3>(3 * static_cast<Eigen::Index>(slot)) - tethers_[k].anchor;
      energy += tethers_[k].stiffness * d.squaredNorm();
      if (gradient != nullptr) g.segment<3>(3 * static_cast<Eigen::Index>(slot)) += 2.0 * tethers_[k].stiffness * d;
    }
    if (gradient == nullptr) return energy;
    gradient->resize(n_free());
    size_t vertex = 0;
    for (int i = 0; i < n_free(); ++i) {
      const auto [v, j] = variables_[static_cast<size_t>(i)];
      while (vertices_[vertex] != v) ++vertex;
      (*gradient)(i) = frames_[static_cast<size_t>(v)].row(j).dot(g.segment<3>(3 * static_cast<Eigen::Index>(vertex)));
    }
    return energy;
  }

 private:
  /// The inner unknowns (all three coordinates of each moving vertex) for local unknowns y.
  [[nodiscard]] Eigen::VectorXd positions(const Eigen::VectorXd& y) const {
    Eigen::VectorXd x(3 * static_cast<Eigen::Index>(vertices_.size()));
    size_t vertex = 0;
    Eigen::Vector3d local = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < variables_.size(); ++i) {
      const int v = variables_[i].first;
      if (i == 0 || v != variables_[i - 1].first) local = frames_[static_cast<size_t>(v)] * reference_.row(v).transpose();
      local(variables_[i].second) = y(static_cast<Eigen::Index>(i));
      if (i + 1 == variables_.size() || variables_[i + 1].first != v) {
        x.segment<3>(3 * static_cast<Eigen::Index>(vertex++)) = frames_[static_cast<size_t>(v)].transpose() * local;
      }
    }
    return x;
  }

  MapEnergy<D>& inner_;
  const std::vector<Eigen::Matrix3d>& frames_;
  Eigen::MatrixX3d& X_;
  Eigen::MatrixX3d reference_;  // the fixed local coordinates are read from here
  std::vector<std::pair<int, int>> variables_;  // (vertex, frame row)
  std::vector<int> vertices_;                   // moving vertices, increasing
  const std::vector<Tether>& tethers_;
  std::vector<int> tether_slots_;  // per tether, its vertex's place in vertices_ (-1: fixed)
};

/// Simplices with at least one entry that moves (the others cannot change and would hold eps up
/// if inverted).
template <int D>
std::vector<MapSimplex<D>> movable_simplices(const std::vector<MapSimplex<D>>& simplices,
                                             const Eigen::Matrix<char, Eigen::Dynamic, 3>& free_mask) {
  std::vector<MapSimplex<D>> movable;
  movable.reserve(simplices.size());
  for (const MapSimplex<D>& s : simplices) {
    bool has_free = false;
    for (int v : s.vertices)
      for (int a : s.axes) has_free = has_free || free_mask(v, a) != 0;
    if (has_free) movable.push_back(s);
  }
  return movable;
}

/// `stop_when_slow`: also stop after an eps update that left more than options.slow_progress_ratio
/// of the simplices inverted before it (the rest is local work, see optimise_foldover_free).
template <int D, class Energy>
FoldoverFreeStats minimise_foldover_free(Energy& energy, const std::vector<MapSimplex<D>>& movable, Eigen::MatrixX3d& X,
                                         const MapEnergyOptions& options, bool stop_when_slow = false) {
  FoldoverFreeStats stats;
  double min_det = energy.min_det();
  stats.n_inverted_before = energy.n_inverted();
  Eigen::VectorXd x = energy.get();
  const double barrier_eps = 1e-10;
  stats.energy_before = min_det > 0.0 ? energy.evaluate(x, barrier_eps, nullptr) : std::numeric_limits<double>::infinity();
  if (energy.n_free() == 0) {
    stats.n_inverted_after = stats.n_inverted_before;
    stats.energy_after = stats.energy_before;
    return stats;
  }
  // First step length: a hundredth of the mean edge of the simplices.
  double mean_edge = 0.0;
  for (const MapSimplex<D>& s : movable) mean_edge += (X.row(s.vertices[1]) - X.row(s.vertices[0])).norm();
  mean_edge /= static_cast<double>(movable.size());
  const double step0 = 1e-2 * mean_edge;
  double eps = std::sqrt(1e-12 + 0.04 * std::pow(std::min(min_det, 0.0), 2));
  // The energy at the start of each eps is also where its L-BFGS starts: one evaluation, with gradient.
  Eigen::VectorXd gradient;
  double previous = energy.evaluate(x, eps, &gradient);
  int untangled_iterations = 0, fewest_inverted = stats.n_inverted_before, stalled = 0;
  int inverted_before_update = stats.n_inverted_before;
  for (; stats.n_outer_iterations < options.max_outer_iterations; ++stats.n_outer_iterations) {
    const double e = minimise_lbfgs(energy, x, previous, std::move(gradient), eps, options.max_lbfgs_iterations,
                                    options.lbfgs_memory, step0);
    min_det = energy.min_det();
    const int n_inverted = energy.n_inverted_at_last_determinants();
    logger().trace("foldover-free map, eps update {}: {} inverted, min det {:.3g}, energy {:.9g}, eps {:.3g}, {} evaluations",
                   stats.n_outer_iterations, n_inverted, min_det, e, eps, energy.n_evaluations());
    if (stop_when_slow && n_inverted > 0 && n_inverted > options.slow_progress_ratio * inverted_before_update) {
      ++stats.n_outer_iterations;
      break;
    }
    inverted_before_update = n_inverted;
    if (n_inverted < fewest_inverted) {
      fewest_inverted = n_inverted;
      stalled = 0;
    } else if (n_inverted > 0 && ++stalled >= options.stall_iterations) {
      ++stats.n_outer_iterations;
      break;
    }
    // Garanzha et al. 2021: eps follows the smallest determinant, shrinking as the map untangles.
    const double sigma = std::max(1.0 - e / previous, 1e-1);
    const double mu = (1.0 - sigma) * chi(min_det, eps).first;
    eps = min_det < mu ? 2.0 * std::sqrt(mu * (mu - min_det)) : barrier_eps;
    if (min_det > 0.0) {
      ++untangled_iterations;
      if (std::abs(previous - e) <= options.relative_tolerance * e || untangled_iterations > options.max_untangled_iterations)
        break;
    }
    previous = energy.evaluate(x, eps, &gradient);
  }
  energy.set(x);
  stats.n_inverted_after = energy.n_inverted();
  stats.energy_after =
      stats.n_inverted_after == 0 ? energy.evaluate(x, barrier_eps, nullptr) : std::numeric_limits<double>::infinity();
  energy.set(x);
  stats.n_evaluations = energy.n_evaluations();
  return stats;
}

}  // namespace

namespace {

template <int D>
double jacobian_determinant(const MapSimplex<D>& simplex, const Eigen::MatrixX3d& X) {
  Eigen::Matrix<double, D, D> E;
  for (int k = 0; k < D; ++k)
    for (int r = 0; r < D; ++r) {
      const int axis = simplex.axes[static_cast<size_t>(r)];
      E(r, k) = X(simplex.vertices[static_cast<size_t>(k + 1)], axis) - X(simplex.vertices[0], axis);
    }
  return (E * simplex.reference_inverse).determinant();
}

/// free_mask restricted to the vertices within `rings` rings (through shared simplices) of the
/// simplices whose `inverted` entry is set.
template <int D>
Eigen::Matrix<char, Eigen::Dynamic, 3> free_near(const std::vector<MapSimplex<D>>& simplices, const std::vector<char>& inverted,
                                                 const Eigen::Matrix<char, Eigen::Dynamic, 3>& free_mask, int rings) {
  std::vector<char> near(static_cast<size_t>(free_mask.rows()), 0);
  for (size_t s = 0; s < simplices.size(); ++s)
    if (inverted[s] != 0)
      for (int v : simplices[s].vertices) near[static_cast<size_t>(v)] = 1;
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<char> grown = near;
    for (const MapSimplex<D>& simplex : simplices)
      if (std::any_of(simplex.vertices.begin(), simplex.vertices.end(), [&](int v) { return near[static_cast<size_t>(v)] != 0; }))
        for (int v : simplex.vertices) grown[static_cast<size_t>(v)] = 1;
    near.swap(grown);
  }
  Eigen::Matrix<char, Eigen::Dynamic, 3> local = free_mask;
  for (Eigen::Index v = 0; v < local.rows(); ++v)
    if (near[static_cast<size_t>(v)] == 0) local.row(v).setZero();
  return local;
}

template <int D>
FoldoverFreeStats minimise_on(const std::vector<MapSimplex<D>>& simplices, const Eigen::Matrix<char, Eigen::Dynamic, 3>& free_mask,
                              Eigen::MatrixX3d& X, const MapEnergyOptions& options, bool stop_when_slow = false) {
  const std::vector<MapSimplex<D>> movable = movable_simplices(simplices, free_mask);
  if (movable.empty()) return {};
  MapEnergy<D> energy(movable, free_mask, X, options.theta);
  return minimise_foldover_free<D>(energy, movable, X, options, stop_when_slow);
}

}  // namespace

template <int D>
FoldoverFreeStats optimise_foldover_free(const std::vector<MapSimplex<D>>& simplices,
                                         const Eigen::Matrix<char, Eigen::Dynamic, 3>& free_mask, Eigen::MatrixX3d& X,
                                         const MapEnergyOptions& options) {
  if (options.local_untangling_rings <= 0) return minimise_on<D>(simplices, free_mask, X, options);
  // 1. The whole map while each eps update untangles most of what is left.
  const std::vector<MapSimplex<D>> movable = movable_simplices(simplices, free_mask);
  FoldoverFreeStats stats = minimise_on<D>(movable, free_mask, X, options, true);
  if (stats.n_inverted_after == 0) return stats;
  auto inverted = [&] {
    std::vector<char> flags(movable.size(), 0);
    for (size_t s = 0; s < movable.size(); ++s) flags[s] = jacobian_determinant(movable[s], X) > 0.0 ? 0 : 1;
    return flags;
  };
  // 2. What is left is local: only the vertices near it move (the eps updates it needs then cost
  // a small part of the map each).
  const FoldoverFreeStats local =
      minimise_on<D>(movable, free_near(movable, inverted(), free_mask, options.local_untangling_rings), X, options);
  // 3. The whole map again, without the simplices still inverted (left to the caller's untangler):
  // the others start positive, so eps starts at the barrier and the true energy is minimised.
  const std::vector<char> still_inverted = inverted();
  std::vector<MapSimplex<D>> positive;
  for (size_t s = 0; s < movable.size(); ++s)
    if (still_inverted[s] == 0) positive.push_back(movable[s]);
  const FoldoverFreeStats whole = minimise_on<D>(positive, free_mask, X, options);
  logger().debug("foldover-free map: inverted {} -> {} (whole map, {} eps updates) -> {} (within {} rings, {} eps updates) -> {} "
                 "({} left out of the last pass, {} eps updates)",
                 stats.n_inverted_before, stats.n_inverted_after, stats.n_outer_iterations, local.n_inverted_after,
                 options.local_untangling_rings, local.n_outer_iterations, whole.n_inverted_after,
                 std::count(still_inverted.begin(), still_inverted.end(), 1), whole.n_outer_iterations);
  stats.n_outer_iterations += local.n_outer_iterations + whole.n_outer_iterations;
  stats.n_evaluations += local.n_evaluations + whole.n_evaluations;
  const std::vector<char> final_inverted = inverted();
  stats.n_inverted_after = static_cast<int>(std::count(final_inverted.begin(), final_inverted.end(), 1));
  stats.energy_after = stats.n_inverted_after == 0 ? whole.energy_after : std::numeric_limits<double>::infinity();
  return stats;
}

FoldoverFreeStats optimise_foldover_free_in_frames(const std::vector<MapSimplex<3>>& simplices,
                                                   const std::vector<Eigen::Matrix3d>& frames,
                                                   const Eigen::Matrix<char, Eigen::Dynamic, 3>& local_free_mask,
                                                   const std::vector<Tether>& tethers, Eigen::MatrixX3d& X,
                                                   const MapEnergyOptions& options) {
  Eigen::Matrix<char, Eigen::Dynamic, 3> moving = Eigen::Matrix<char, Eigen::Dynamic, 3>::Zero(X.rows(), 3);
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    if (local_free_mask.row(v).any()) moving.row(v).setOnes();
  const std::vector<MapSimplex<3>> movable = movable_simplices(simplices, moving);
  if (movable.empty()) return {};
  MapEnergy<3> inner(movable, moving, X, options.theta);
  FramedEnergy<3> energy(inner, frames, local_free_mask, tethers, X);
  return minimise_foldover_free<3>(energy, movable, X, options);
}

template bool set_reference<2>(MapSimplex<2>&, const Eigen::Matrix<double, 2, 2>&);
template bool set_reference<3>(MapSimplex<3>&, const Eigen::Matrix<double, 3, 3>&);
template FoldoverFreeStats optimise_foldover_free<2>(const std::vector<MapSimplex<2>>&,
                                                     const Eigen::Matrix<char, Eigen::Dynamic, 3>&, Eigen::MatrixX3d&,
                                                     const MapEnergyOptions&);
template FoldoverFreeStats optimise_foldover_free<3>(const std::vector<MapSimplex<3>>&,
                                                     const Eigen::Matrix<char, Eigen::Dynamic, 3>&, Eigen::MatrixX3d&,
                                                     const MapEnergyOptions&);

}  // namespace polyskel::polycut::detail
