// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Graph-cut PolyCube labelling, thesis §2.4.1 (Eq. 2.1-2.3); Livesu, Vining, Sheffer,
/// Gregson, Scateni, "PolyCut: Monotone Graph-Cuts for PolyCube Base-Complex Construction",
/// ACM TOG 32(6), 2013.
///
///   E(S) = sum_t F_t(s_t) + c * sum_{pq} C_pq(s_p, s_q)                       (2.1)
///   F_t(s) = 1 - exp(-((n_t . s - 1) / sigma_F)^2 / 2),  sigma_F = 0.2          (2.2)
///   C_pq = exp(-((n_p . n_q - 1) / sigma_C)^2 / 2) if s_p != s_q, sigma_C = 0.25 (2.3)
/// Triangles sharing an edge or a vertex never take opposite labels (hard).
///
/// Deviation from the thesis (on by default, `area_weighted`): F_t is weighted by the
/// triangle's area and C_pq by the edge's length, both relative to the mesh mean, so a
/// non-uniform tessellation (CAD models, adaptive meshes) is labelled like a uniform one;
/// on a uniform mesh both weights are 1 and the energy is the thesis' own.

#include <cstdint>
#include <optional>
#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/polycut/alpha_expansion.h"
#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut {

struct GraphCutLabelingOptions {
  double compactness = 3.0;         ///< c of Eq. 2.1 (thesis default 3)
  double fidelity_sigma = 0.2;      ///< sigma of Eq. 2.2
  double compactness_sigma = 0.25;  ///< sigma of Eq. 2.3
  bool area_weighted = true;        ///< weight F by area and C by edge length (see above)
  AlphaExpansionOptions expansion;  ///< solver controls
  void validate() const;            ///< @throws InvalidInputError naming the field
};

/// The mesh-dependent, labelling-independent part of Eq. 2.1, computed once per mesh and
/// reused by every graph cut of the hill climbing.
class PolycubeEnergy {
 public:
  PolycubeEnergy(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                 const GraphCutLabelingOptions& options);

  [[nodiscard]] int n_faces() const { return static_cast<int>(fidelity_.rows()); }
  /// F_t(s) of Eq. 2.2 (unweighted), #F x 6.
  [[nodiscard]] const Eigen::Matrix<double, Eigen::Dynamic, 6>& fidelity() const { return fidelity_; }
  /// Area weight of each face (1 when not area-weighted).
  [[nodiscard]] const Eigen::VectorXd& face_weights() const { return face_weights_; }
  [[nodiscard]] const Eigen::MatrixX3d& normals() const { return normals_; }
  /// c of Eq. 2.1.
  [[nodiscard]] double compactness() const { return compactness_; }

  /// The energy with an additive bias on the fidelity (#F x 6, may be empty) and per-face
  /// allowed-label masks (bit l set = label l allowed; empty = all allowed).
  [[nodiscard]] LabelingEnergy make(const Eigen::Matrix<double, Eigen::Dynamic, 6>* bias = nullptr,
                                    const std::vector<std::uint8_t>* allowed = nullptr) const;

  /// The sub-problem of a local re-cut (LabelingEnergy::free_nodes): faces `region`
  /// (ascending) may change, among the labels of `region_masks[i]` for region[i] (empty: all;
  /// faces with no label left stay fixed), with an optional bias (#F x 6) and the fidelity
  /// divided by `fidelity_divisor` (which raises c by that factor).
  [[nodiscard]] LabelingEnergy make_region(const std::vector<int>& region,
                                           const Eigen::Matrix<double, Eigen::Dynamic, 6>* bias,
                                           const std::vector<std::uint8_t>& region_masks,
                                           double fidelity_divisor = 1.0) const;

  /// Unbiased energy of a labelling (the thesis' E(S), with our weights).
  [[nodiscard]] double evaluate(const Labeling& labels) const;

 private:
  Eigen::MatrixX3d normals_;
  double compactness_ = 0.0;
  Eigen::VectorXd face_weights_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> fidelity_;
  std::shared_ptr<const LabelingEnergy::Pairs> pairs_;
  std::shared_ptr<const std::vector<double>> pair_weights_;
  std::shared_ptr<const PairIncidence> incidence_;
};

/// The graph-cut labelling of §2.4.1 from a feasible start (the best single label).
Labeling compute_graphcut_labeling(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                   const GraphCutLabelingOptions& options = {});

/// The closest-axis labelling (argmax n . s): the trivial floor.
Labeling compute_closest_axis_labeling(const TriMesh& mesh);

}  // namespace polyskel::polycut
