// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The PolyCube deformation machinery shared by §2.4.3 (tentative PolyCube) and §2.5
/// (positioning): per-vertex target rotations and the edge-based least squares of Eq. 2.4,
/// free, with soft planarity, or with hard planarity. Private to src/polycut.

#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "polycut/detail/polycube_charts.h"
#include "polyskel/core/types.h"
#include "polyskel/polycut/tet_meshing.h"

namespace polyskel::polycut::detail {

/// @throws InvalidInputError when `volume` is not a tet mesh of `surface` (vertex counts).
void check_volume_inputs(const TriMesh& surface, const TetMeshingResult& volume);

/// Unique undirected edges (first < second, lexicographic order) of a tet mesh.
Eigen::MatrixX2i unique_tet_edges(const Eigen::Matrix<int, Eigen::Dynamic, 4>& T);

/// Sparse symmetric positive definite solver (CHOLMOD supernodal Cholesky): factorise once,
/// solve many right-hand sides. The symbolic analysis (fill-reducing ordering, supernodes) is kept
/// and reused when a matrix of the same pattern is factorised again, here or in `same_pattern`.
/// Not thread-safe per object (one CHOLMOD workspace per solver); distinct solvers may run concurrently.
class SpdSolver {
 public:
  SpdSolver();
  ~SpdSolver();
  SpdSolver(SpdSolver&&) noexcept;
  SpdSolver& operator=(SpdSolver&&) noexcept;
  /// @throws SolverError naming `what` when A is not numerically positive definite.
  void factorize(const Eigen::SparseMatrix<double>& A, const char* what, const SpdSolver* same_pattern = nullptr);
  /// The symbolic analysis of A alone (a later factorize of A's pattern reuses it). The analysis
  /// may call METIS, whose random generator is global: analyse serially, factorise in parallel.
  void analyse(const Eigen::SparseMatrix<double>& A, const char* what);
  [[nodiscard]] Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

 private:
  bool prepare_analysis(Eigen::SparseMatrix<double>& lower, const char* what, const SpdSolver* same_pattern);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

using Rotations = std::vector<Eigen::Matrix3d>;

class DeformationEngine {
 public:
  /// F: surface triangles indexing the first vertices of `tets`; charts from analyse_polycube_charts.
  DeformationEngine(const Eigen::MatrixX3i& F, const TetMesh& tets, const PolycubeCharts& charts);

  /// Per-vertex rotations at geometry U (§2.4.3): the minimum rotation taking the normal of each
  /// chart-interior vertex to its label direction, propagated harmonically over the tet graph to
  /// chart-boundary and interior vertices and projected back onto SO(3).
  /// @throws InvalidInputError (first call) when the labelling has no chart-interior vertex.
  [[nodiscard]] Rotations rotations(const Eigen::MatrixX3d& U);

  /// Eq. 2.4 with edge vectors of U rotated by `R`: returns the new positions.
  [[nodiscard]] Eigen::MatrixX3d solve_free(const Eigen::MatrixX3d& U, const Rotations& R);
  /// Eq. 2.4 plus weight * sum over chart edges of the squared coordinate difference along the
  /// chart's axis (§2.5, soft planarity). Factorisations are cached per weight.
  [[nodiscard]] Eigen::MatrixX3d solve_soft_planar(const Eigen::MatrixX3d& U, const Rotations& R, double weight);
  /// Eq. 2.4 with every chart vertex constrained to its plane's coordinate, the plane coordinates
  /// being unknowns of the same solve (§2.5, hard planarity). Returns positions; the coordinate of
  /// each plane is written to `plane_coordinates` when not null.
  [[nodiscard]] Eigen::MatrixX3d solve_hard_planar(const Eigen::MatrixX3d& U, const Rotations& R,
                                                   Eigen::VectorXd* plane_coordinates = nullptr);

  /// Eq. 2.4 for the interior vertices only, with identity rotations: the edge vectors of
  /// `target` are kept as well as possible while the surface vertices (the first rows) are fixed
  /// at `surface_positions` (§2.5: "keeping surface vertex positions fixed").
  [[nodiscard]] Eigen::MatrixX3d solve_interior(const Eigen::MatrixX3d& target, const Eigen::MatrixX3d& surface_positions);

  [[nodiscard]] const Eigen::MatrixX2i& edges() const { return edges_; }

 private:
  [[nodiscard]] Eigen::MatrixX3d edge_rhs(const Eigen::MatrixX3d& U, const Rotations& R) const;
  void build_rotation_field();
  void build_hard_systems();

  Eigen::MatrixX3i F_;
  const PolycubeCharts& charts_;
  int n_vertices_ = 0;
  Eigen::MatrixX2i edges_;
  Eigen::SparseMatrix<double> laplacian_;  // L = D^T D over the tet edges, unweighted (Eq. 2.4)
  std::array<Eigen::SparseMatrix<double>, 3> chart_laplacian_;  // surface edges of charts per axis
  // Harmonic propagation of rotations: free vertices and their system.
  std::vector<int> constrained_, free_, free_index_;
  Eigen::SparseMatrix<double> free_constrained_;  // L_FC
  SpdSolver rotation_solver_;                     // L_FF
  bool has_rotation_field_ = false;
  bool has_free_solver_ = false;
  SpdSolver free_solver_;
  std::map<double, std::array<SpdSolver, 3>> soft_solvers_;
  // Hard planarity: per axis, reduced variable of each vertex (free vertices first, planes after).
  bool has_hard_ = false;
  std::array<Eigen::VectorXi, 3> hard_variable_;
  std::array<int, 3> hard_n_free_{};
  std::array<Eigen::SparseMatrix<double>, 3> hard_P_;
  std::array<SpdSolver, 3> hard_solvers_;
  bool has_interior_ = false;
  SpdSolver interior_solver_;
  Eigen::SparseMatrix<double> interior_surface_;  // L_IS
};

/// Area-weighted angle (degrees) between face normals of surface (V, F) and their label
/// directions: mean and max.
struct NormalDeviation {
  double mean_deg = 0.0;
  double max_deg = 0.0;
};
NormalDeviation normal_deviation(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::VectorXi& labeling);

}  // namespace polyskel::polycut::detail
