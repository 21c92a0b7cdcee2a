// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/deformation_engine.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cholmod.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/core/timer.h"
#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut::detail {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

void check_volume_inputs(const TriMesh& surface, const TetMeshingResult& volume) {
  if (volume.n_surface_vertices != surface.n_vertices() || volume.tets.V.rows() < surface.n_vertices())
    throw InvalidInputError(fmt::format("tet mesh has {} surface vertices, the surface {}",
                                        volume.n_surface_vertices, surface.n_vertices()));
  if (volume.tets.T.rows() == 0) throw InvalidInputError("empty tet mesh");
}

Eigen::MatrixX2i unique_tet_edges(const Eigen::Matrix<int, Eigen::Dynamic, 4>& T) {
  std::vector<std::uint64_t> keys;
  keys.reserve(static_cast<size_t>(T.rows()) * 6);
  for (int t = 0; t < T.rows(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const auto i = static_cast<std::uint64_t>(std::min(T(t, a), T(t, b)));
        const auto j = static_cast<std::uint64_t>(std::max(T(t, a), T(t, b)));
        keys.push_back(i << 32 | j);
      }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  Eigen::MatrixX2i edges(static_cast<Eigen::Index>(keys.size()), 2);
  for (size_t e = 0; e < keys.size(); ++e) {
    edges(static_cast<Eigen::Index>(e), 0) = static_cast<int>(keys[e] >> 32);
    edges(static_cast<Eigen::Index>(e), 1) = static_cast<int>(keys[e] & 0xffffffffu);
  }
  return edges;
}

// === SpdSolver (CHOLMOD, supernodal LL^T)

struct SpdSolver::Impl {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  // Pattern of the analysed matrix (lower triangle), to decide whether a symbolic analysis can be reused.
  std::vector<int> outer, inner;
  Impl() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
    common.supernodal = CHOLMOD_AUTO;
  }
  ~Impl() {
    if (factor) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};
SpdSolver::SpdSolver() : impl_(std::make_unique<Impl>()) {}
SpdSolver::~SpdSolver() = default;
SpdSolver::SpdSolver(SpdSolver&&) noexcept = default;
SpdSolver& SpdSolver::operator=(SpdSolver&&) noexcept = default;

namespace {

/// CHOLMOD view (no copy) of a compressed lower-triangular matrix.
cholmod_sparse cholmod_view(SparseMatrix& lower) {
  cholmod_sparse view{};
  view.nrow = static_cast<size_t>(lower.rows());
  view.ncol = static_cast<size_t>(lower.cols());
  view.nzmax = static_cast<size_t>(lower.nonZeros());
  view.p = lower.outerIndexPtr();
  view.i = lower.innerIndexPtr();
  view.x = lower.valuePtr();
  view.stype = -1;  // symmetric, lower triangle stored
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

}  // namespace

namespace {

/// The lower triangle of A, compressed (the CHOLMOD view points into it).
SparseMatrix lower_triangle(const SparseMatrix& A) {
  SparseMatrix lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  return lower;
}

}  // namespace

/// Makes impl.factor a symbolic analysis of `lower`'s pattern: kept when it already is, else
/// copied from `same_pattern` when that is one, else computed. Returns whether one was reused.
bool SpdSolver::prepare_analysis(SparseMatrix& lower, const char* what, const SpdSolver* same_pattern) {
  Impl& impl = *impl_;
  cholmod_sparse view = cholmod_view(lower);
  const std::vector<int> outer(lower.outerIndexPtr(), lower.outerIndexPtr() + lower.outerSize() + 1);
  const std::vector<int> inner(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  if (impl.factor && impl.outer == outer && impl.inner == inner) return true;  // refactorise with it
  bool analysed = false;
  if (impl.factor) cholmod_free_factor(&impl.factor, &impl.common);
  const Impl* source = same_pattern ? same_pattern->impl_.get() : nullptr;
  if (source && source->factor && source->outer == outer && source->inner == inner) {
    impl.factor = cholmod_copy_factor(source->factor, &impl.common);
    analysed = impl.factor != nullptr;
  }
  if (!analysed) impl.factor = cholmod_analyze(&view, &impl.common);
  if (!impl.factor) throw SolverError(fmt::format("sparse Cholesky analysis failed ({})", what));
  impl.outer = outer;
  impl.inner = inner;
  return analysed;
}

void SpdSolver::analyse(const SparseMatrix& A, const char* what) {
  SparseMatrix lower = lower_triangle(A);
  (void)prepare_analysis(lower, what, nullptr);
}

void SpdSolver::factorize(const SparseMatrix& A, const char* what, const SpdSolver* same_pattern) {
  const Timer timer;
  SparseMatrix lower = lower_triangle(A);
  cholmod_sparse view = cholmod_view(lower);
  Impl& impl = *impl_;
  const bool analysed = prepare_analysis(lower, what, same_pattern);
  const int ok = cholmod_factorize(&view, impl.factor, &impl.common);
  logger().debug("factorised {} ({} x {}, {} nonzeros{}) in {:.3f} s", what, A.rows(), A.cols(), A.nonZeros(),
                 analysed ? ", symbolic analysis reused" : "", timer.seconds());
  if (!ok || impl.common.status == CHOLMOD_NOT_POSDEF || impl.factor->minor < impl.factor->n)
    throw SolverError(fmt::format("singular system ({}): a component without constraints?", what));
  if (impl.common.status < CHOLMOD_OK) throw SolverError(fmt::format("sparse Cholesky factorisation failed ({})", what));
}

Eigen::MatrixXd SpdSolver::solve(const Eigen::MatrixXd& B) const {
  Impl& impl = *impl_;
  if (!impl.factor) throw SolverError("sparse solve before factorisation");
  Eigen::MatrixXd rhs = B;
  cholmod_dense view{};
  view.nrow = static_cast<size_t>(rhs.rows());
  view.ncol = static_cast<size_t>(rhs.cols());
  view.nzmax = static_cast<size_t>(rhs.size());
  view.d = static_cast<size_t>(rhs.rows());
  view.x = rhs.data();
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, impl.factor, &view, &impl.common);
  if (!x) throw SolverError("sparse solve failed");
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), rhs.rows(), rhs.cols());
  cholmod_free_dense(&x, &impl.common);
  if (!X.allFinite()) throw SolverError("sparse solve produced non-finite values");
  return X;
}

// === DeformationEngine

namespace {

SparseMatrix laplacian_of_edges(int n, const std::vector<std::pair<int, int>>& edges, double weight) {
  Triplets triplets;
  triplets.reserve(edges.size() * 4);
  for (const auto& [i, j] : edges) {
    triplets.emplace_back(i, i, weight);
    triplets.emplace_back(j, j, weight);
    triplets.emplace_back(i, j, -weight);
    triplets.emplace_back(j, i, -weight);
  }
  SparseMatrix L(n, n);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

/// Pins vertex (or variable) `k` with weight 1: Eq. 2.4 is translation invariant, so the
/// minimiser keeps x_k exactly at its target and is otherwise unchanged.
SparseMatrix pinned(SparseMatrix A, int k) {
  A.coeffRef(k, k) += 1.0;
  A.makeCompressed();
  return A;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

}  // namespace

DeformationEngine::DeformationEngine(const Eigen::MatrixX3i& F, const TetMesh& tets, const PolycubeCharts& charts)
    : F_(F), charts_(charts), n_vertices_(static_cast<int>(tets.V.rows())) {
  edges_ = unique_tet_edges(tets.T);
  std::vector<std::pair<int, int>> edge_list(static_cast<size_t>(edges_.rows()));
  for (int e = 0; e < edges_.rows(); ++e) edge_list[static_cast<size_t>(e)] = {edges_(e, 0), edges_(e, 1)};
  laplacian_ = laplacian_of_edges(n_vertices_, edge_list, 1.0);
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<std::pair<int, int>> chart_edges;
    for (int f = 0; f < F_.rows(); ++f) {
      if (label_axis(charts_.chart_label[static_cast<size_t>(charts_.chart_of_face(f))]) != axis) continue;
      for (int k = 0; k < 3; ++k) chart_edges.emplace_back(F_(f, k), F_(f, (k + 1) % 3));
    }
    chart_laplacian_[static_cast<size_t>(axis)] = laplacian_of_edges(n_vertices_, chart_edges, 0.5);
  }
}

void DeformationEngine::build_rotation_field() {
  free_index_.assign(static_cast<size_t>(n_vertices_), -1);
  std::vector<int> constrained_index(static_cast<size_t>(n_vertices_), -1);
  for (int v = 0; v < n_vertices_; ++v) {
    const bool is_constrained = v < charts_.interior_label.size() && charts_.interior_label(v) >= 0;
    if (is_constrained) {
      constrained_index[static_cast<size_t>(v)] = static_cast<int>(constrained_.size());
      constrained_.push_back(v);
    } else {
      free_index_[static_cast<size_t>(v)] = static_cast<int>(free_.size());
      free_.push_back(v);
    }
  }
  if (constrained_.empty())
    throw InvalidInputError("labelling has no chart-interior vertex: the mesh is too coarse to deform");
  Triplets ff, fc;
  for (int k = 0; k < laplacian_.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(laplacian_, k); it; ++it) {
      const int row = free_index_[static_cast<size_t>(it.row())];
      if (row < 0) continue;
      const int col_free = free_index_[static_cast<size_t>(it.col())];
      if (col_free >= 0) ff.emplace_back(row, col_free, it.value());
      else fc.emplace_back(row, constrained_index[static_cast<size_t>(it.col())], it.value());
    }
  const auto n_free = static_cast<int>(free_.size());
  SparseMatrix L_ff(n_free, n_free);
  L_ff.setFromTriplets(ff.begin(), ff.end());
  free_constrained_.resize(n_free, static_cast<int>(constrained_.size()));
  free_constrained_.setFromTriplets(fc.begin(), fc.end());
  if (n_free > 0) rotation_solver_.factorize(L_ff, "rotation propagation");
}

Rotations DeformationEngine::rotations(const Eigen::MatrixX3d& U) {
  if (!has_rotation_field_) {
    build_rotation_field();  // on first use: the surface-map engine never needs it
    has_rotation_field_ = true;
  }
  // Area-weighted normals of the chart-interior vertices at the current geometry.
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(n_vertices_, 3);
  for (int f = 0; f < F_.rows(); ++f) {
    const Vec3 a = U.row(F_(f, 0)).transpose();
    const Vec3 n = (Vec3(U.row(F_(f, 1)).transpose()) - a).cross(Vec3(U.row(F_(f, 2)).transpose()) - a);
    for (int k = 0; k < 3; ++k) N.row(F_(f, k)) += n.transpose();
  }
  const auto n_constrained = static_cast<int>(constrained_.size());
  Eigen::MatrixXd known(n_constrained, 9);
  tbb::parallel_for(0, n_constrained, [&](int c) {
    const int v = constrained_[static_cast<size_t>(c)];
    const Vec3 n = N.row(v).transpose();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (n.norm() > 0.0)
      R = Eigen::Quaterniond::FromTwoVectors(n, label_direction(charts_.interior_label(v))).toRotationMatrix();
    known.row(c) = Eigen::Map<const Eigen::Matrix<double, 1, 9>>(R.data());
  });
  Rotations result(static_cast<size_t>(n_vertices_));
  for (int c = 0; c < n_constrained; ++c) {
    const Eigen::Matrix<double, 1, 9> row = known.row(c);  // rows of `known` are strided: copy
    result[static_cast<size_t>(constrained_[static_cast<size_t>(c)])] = Eigen::Map<const Eigen::Matrix3d>(row.data());
  }
  if (free_.empty()) return result;
  // Harmonic extension of the 9 matrix entries (L_FF X_F = -L_FC X_C), then SO(3) projection.
  const Eigen::MatrixXd rhs = -(free_constrained_ * known);
  const Eigen::MatrixXd X = rotation_solver_.solve(rhs);
  tbb::parallel_for(0, static_cast<int>(free_.size()), [&](int i) {
    const Eigen::Matrix<double, 1, 9> row = X.row(i);
    result[static_cast<size_t>(free_[static_cast<size_t>(i)])] = nearest_rotation(Eigen::Map<const Eigen::Matrix3d>(row.data()));
  });
  return result;
}

Eigen::MatrixX3d DeformationEngine::edge_rhs(const Eigen::MatrixX3d& U, const Rotations& R) const {
  // b = D^T t with t_ij = (R_i + R_j) / 2 (u_i - u_j): Eq. 2.4's normal equations are L u = b.
  Eigen::MatrixX3d b = Eigen::MatrixX3d::Zero(n_vertices_, 3);
  for (int e = 0; e < edges_.rows(); ++e) {
    const int i = edges_(e, 0), j = edges_(e, 1);
    const Vec3 t = 0.5 * (R[static_cast<size_t>(i)] + R[static_cast<size_t>(j)]) * (U.row(i) - U.row(j)).transpose();
    b.row(i) += t.transpose();
    b.row(j) -= t.transpose();
  }
  return b;
}

Eigen::MatrixX3d DeformationEngine::solve_free(const Eigen::MatrixX3d& U, const Rotations& R) {
  if (!has_free_solver_) {
    free_solver_.factorize(pinned(laplacian_, 0), "Eq. 2.4");
    has_free_solver_ = true;
  }
  Eigen::MatrixX3d b = edge_rhs(U, R);
  b.row(0) += U.row(0);
  return free_solver_.solve(b);
}

Eigen::MatrixX3d DeformationEngine::solve_soft_planar(const Eigen::MatrixX3d& U, const Rotations& R, double weight) {
  auto it = soft_solvers_.find(weight);
  if (it == soft_solvers_.end()) {
    std::array<SpdSolver, 3> solvers;
    // Chart edges are tet edges: all three systems (and Eq. 2.4's) share one sparsity pattern, so
    // one symbolic analysis (Eq. 2.4's, else the first axis') serves all, and the numeric
    // factorisations, independent, run in parallel (each the same computation whatever the thread).
    auto system = [&](int axis) { return pinned(laplacian_ + weight * chart_laplacian_[static_cast<size_t>(axis)], 0); };
    const SpdSolver* analysed = has_free_solver_ ? &free_solver_ : nullptr;
    if (analysed == nullptr) {
      solvers[0].factorize(system(0), "Eq. 2.4 + soft planarity");
      analysed = &solvers[0];
    }
    tbb::parallel_for(analysed == &solvers[0] ? 1 : 0, 3, [&](int axis) {
      solvers[static_cast<size_t>(axis)].factorize(system(axis), "Eq. 2.4 + soft planarity", analysed);
    });
    it = soft_solvers_.emplace(weight, std::move(solvers)).first;
  }
  Eigen::MatrixX3d b = edge_rhs(U, R);
  b.row(0) += U.row(0);
  Eigen::MatrixX3d result(n_vertices_, 3);
  tbb::parallel_for(0, 3, [&](int axis) {
    result.col(axis) = it->second[static_cast<size_t>(axis)].solve(b.col(axis));
  });
  return result;
}

void DeformationEngine::build_hard_systems() {
  const auto n_surface = static_cast<int>(charts_.vertex_plane.rows());
  std::array<SparseMatrix, 3> hard_systems;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXi& variable = hard_variable_[static_cast<size_t>(axis)];
    variable = Eigen::VectorXi::Constant(n_vertices_, -1);
    int n_free = 0;
    for (int v = 0; v < n_vertices_; ++v)
      if (v >= n_surface || charts_.vertex_plane(v, axis) < 0) variable(v) = n_free++;
    // Planes of this axis get the variables after the free vertices.
    std::vector<int> plane_variable(static_cast<size_t>(charts_.n_planes()), -1);
    int n_variables = n_free;
    for (int p = 0; p < charts_.n_planes(); ++p)
      if (charts_.plane_axis[static_cast<size_t>(p)] == axis) plane_variable[static_cast<size_t>(p)] = n_variables++;
    for (int v = 0; v < n_surface; ++v)
      if (charts_.vertex_plane(v, axis) >= 0) variable(v) = plane_variable[static_cast<size_t>(charts_.vertex_plane(v, axis))];
    Triplets triplets;
    triplets.reserve(static_cast<size_t>(n_vertices_));
    for (int v = 0; v < n_vertices_; ++v) triplets.emplace_back(v, variable(v), 1.0);
    SparseMatrix& P = hard_P_[static_cast<size_t>(axis)];
    P.resize(n_vertices_, n_variables);
    P.setFromTriplets(triplets.begin(), triplets.end());
    hard_systems[static_cast<size_t>(axis)] = pinned(SparseMatrix(P.transpose()) * laplacian_ * P, variable(0));
    hard_solvers_[static_cast<size_t>(axis)].analyse(hard_systems[static_cast<size_t>(axis)], "Eq. 2.4 + hard planarity");
    hard_n_free_[static_cast<size_t>(axis)] = n_free;
  }
  // Three patterns, three analyses (serial, above); the numeric factorisations in parallel.
  tbb::parallel_for(0, 3, [&](int axis) {
    hard_solvers_[static_cast<size_t>(axis)].factorize(hard_systems[static_cast<size_t>(axis)], "Eq. 2.4 + hard planarity");
  });
  has_hard_ = true;
}

Eigen::MatrixX3d DeformationEngine::solve_hard_planar(const Eigen::MatrixX3d& U, const Rotations& R,
                                                      Eigen::VectorXd* plane_coordinates) {
  if (!has_hard_) build_hard_systems();
  const Eigen::MatrixX3d b = edge_rhs(U, R);
  Eigen::MatrixX3d result(n_vertices_, 3);
  std::array<Eigen::VectorXd, 3> z;
  tbb::parallel_for(0, 3, [&](int axis) {
    const auto a = static_cast<size_t>(axis);
    Eigen::VectorXd rhs = hard_P_[a].transpose() * b.col(axis);
    rhs(hard_variable_[a](0)) += U(0, axis);
    z[a] = hard_solvers_[a].solve(rhs);
    result.col(axis) = hard_P_[a] * z[a];
  });
  if (plane_coordinates) {
    plane_coordinates->resize(charts_.n_planes());
    const auto n_surface = static_cast<int>(charts_.vertex_plane.rows());
    for (int v = 0; v < n_surface; ++v)
      for (int axis = 0; axis < 3; ++axis)
        if (charts_.vertex_plane(v, axis) >= 0) (*plane_coordinates)(charts_.vertex_plane(v, axis)) = result(v, axis);
  }
  return result;
}

Eigen::MatrixX3d DeformationEngine::solve_interior(const Eigen::MatrixX3d& target, const Eigen::MatrixX3d& surface_positions) {
  const auto n_surface = static_cast<int>(surface_positions.rows());
  const int n_interior = n_vertices_ - n_surface;
  Eigen::MatrixX3d result(n_vertices_, 3);
  result.topRows(n_surface) = surface_positions;
  if (n_interior == 0) return result;
  if (!has_interior_) {
    const SparseMatrix L_ii = laplacian_.bottomRightCorner(n_interior, n_interior);
    interior_surface_ = laplacian_.bottomLeftCorner(n_interior, n_surface);
    interior_solver_.factorize(L_ii, "Eq. 2.4 with fixed surface");
    has_interior_ = true;
  }
  const Eigen::MatrixX3d b = (laplacian_ * target).bottomRows(n_interior) - interior_surface_ * surface_positions;
  result.bottomRows(n_interior) = interior_solver_.solve(b);
  return result;
}

NormalDeviation normal_deviation(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::VectorXi& labeling) {
  NormalDeviation result;
  double total_area = 0.0;
  for (int f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)).transpose();
    const Vec3 n = (Vec3(V.row(F(f, 1)).transpose()) - a).cross(Vec3(V.row(F(f, 2)).transpose()) - a);
    const double area = 0.5 * n.norm();
    const double cosine = area > 0.0 ? std::clamp(n.normalized().dot(label_direction(labeling(f))), -1.0, 1.0) : -1.0;
    const double angle = std::acos(cosine) * 180.0 / std::numbers::pi;
    result.mean_deg += area * angle;
    result.max_deg = std::max(result.max_deg, angle);
    total_area += area;
  }
  if (total_area > 0.0) result.mean_deg /= total_area;
  return result;
}

}  // namespace polyskel::polycut::detail
