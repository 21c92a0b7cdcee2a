// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/graphcut_labeling.h"

#include <algorithm>
#include <cmath>

#include "polyskel/core/error.h"
#include "polyskel/geometry/mesh_measures.h"

namespace polyskel::polycut {

namespace {
double gaussian(double x, double sigma) { return std::exp(-0.5 * (x / sigma) * (x / sigma)); }
}  // namespace

void GraphCutLabelingOptions::validate() const {
  if (!(compactness >= 0.0)) throw InvalidInputError("compactness must be >= 0");
  if (!(fidelity_sigma > 0.0)) throw InvalidInputError("fidelity_sigma must be > 0");
  if (!(compactness_sigma > 0.0)) throw InvalidInputError("compactness_sigma must be > 0");
}

PolycubeEnergy::PolycubeEnergy(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                               const GraphCutLabelingOptions& options) {
  options.validate();
  const int n_faces = mesh.n_faces();
  compactness_ = options.compactness;
  normals_ = geometry::face_normals(mesh);
  const Eigen::VectorXd areas = geometry::face_areas(mesh);
  const double mean_area = n_faces > 0 ? areas.mean() : 1.0;
  face_weights_ = options.area_weighted && mean_area > 0 ? Eigen::VectorXd(areas / mean_area)
                                                         : Eigen::VectorXd::Ones(n_faces);

  fidelity_.resize(n_faces, kNumLabels);
  for (int f = 0; f < n_faces; ++f)
    for (int l = 0; l < kNumLabels; ++l) {
      const double along = normals_.row(f).dot(label_direction(l).transpose());
      fidelity_(f, l) = 1.0 - gaussian(along - 1.0, options.fidelity_sigma);
    }

  // Edge pairs carry the compactness term; vertex-only pairs only the opposite-label rule.
  LabelingEnergy::Pairs pairs;
  std::vector<double> weights;
  double mean_length = 0.0;
  int n_manifold = 0;
  for (int e = 0; e < adjacency.n_edges(); ++e)
    if (adjacency.is_manifold_edge(e)) {
      mean_length += (mesh.vertex(adjacency.edges(e, 0)) - mesh.vertex(adjacency.edges(e, 1))).norm();
      ++n_manifold;
    }
  mean_length = n_manifold > 0 ? mean_length / n_manifold : 1.0;
  for (int e = 0; e < adjacency.n_edges(); ++e) {
    if (!adjacency.is_manifold_edge(e)) continue;
    const auto faces = adjacency.edge_faces.row(e);
    const double dihedral = gaussian(normals_.row(faces[0]).dot(normals_.row(faces[1])) - 1.0,
                                     options.compactness_sigma);
    const double length = (mesh.vertex(adjacency.edges(e, 0)) - mesh.vertex(adjacency.edges(e, 1))).norm();
    const double weight = options.area_weighted && mean_length > 0 ? length / mean_length : 1.0;
    pairs.push_back({std::min(faces[0], faces[1]), std::max(faces[0], faces[1])});
    weights.push_back(options.compactness * dihedral * weight);
  }
  for (int f = 0; f < n_faces; ++f)
    for (int g : geometry::faces_sharing_a_vertex(mesh, adjacency, f)) {
      if (g <= f) continue;
      bool shares_edge = false;
      for (int k = 0; k < 3; ++k) shares_edge |= adjacency.face_faces(f, k) == g;
      if (shares_edge) continue;
      pairs.push_back({f, g});
      weights.push_back(0.0);
    }
  pairs_ = std::make_shared<const LabelingEnergy::Pairs>(std::move(pairs));
  pair_weights_ = std::make_shared<const std::vector<double>>(std::move(weights));
  incidence_ = build_pair_incidence(*pairs_, *pair_weights_, n_faces);
}

LabelingEnergy PolycubeEnergy::make(const Eigen::Matrix<double, Eigen::Dynamic, 6>* bias,
                                    const std::vector<std::uint8_t>* allowed) const {
  LabelingEnergy energy;
  energy.unary = fidelity_;
  if (bias != nullptr && bias->rows() == fidelity_.rows()) energy.unary += *bias;
  energy.unary.array().colwise() *= face_weights_.array();
  if (allowed != nullptr && !allowed->empty())
    for (int f = 0; f < n_faces(); ++f)
      for (int l = 0; l < kNumLabels; ++l)
        if (!((*allowed)[static_cast<size_t>(f)] >> l & 1)) energy.unary(f, l) = LabelingEnergy::kHardCost;
  energy.pairs = pairs_;
  energy.pair_weights = pair_weights_;
  energy.incidence = incidence_;
  return energy;
}

LabelingEnergy PolycubeEnergy::make_region(const std::vector<int>& region,
                                           const Eigen::Matrix<double, Eigen::Dynamic, 6>* bias,
                                           const std::vector<std::uint8_t>& region_masks,
                                           double fidelity_divisor) const {
  POLYSKEL_CHECK(region_masks.empty() || region_masks.size() == region.size(), "one mask per region face expected");
  const bool biased = bias != nullptr && bias->rows() == fidelity_.rows();
  LabelingEnergy energy;
  energy.n_all_nodes = n_faces();
  energy.free_nodes.reserve(region.size());
  for (size_t i = 0; i < region.size(); ++i)
    if (region_masks.empty() || region_masks[i] != 0) energy.free_nodes.push_back(region[i]);
  energy.unary.resize(static_cast<Eigen::Index>(energy.free_nodes.size()), kNumLabels);
  size_t row = 0;
  for (size_t i = 0; i < region.size(); ++i) {
    const std::uint8_t mask = region_masks.empty() ? kAllLabels : region_masks[i];
    if (mask == 0) continue;
    const int f = region[i];
    for (int l = 0; l < kNumLabels; ++l) {
      const double fidelity = fidelity_(f, l) + (biased ? (*bias)(f, l) : 0.0);
      energy.unary(static_cast<Eigen::Index>(row), l) =
          (mask >> l & 1) ? fidelity * face_weights_(f) / fidelity_divisor : LabelingEnergy::kHardCost;
    }
    ++row;
  }
  energy.pairs = pairs_;
  energy.pair_weights = pair_weights_;
  energy.incidence = incidence_;
  return energy;
}

double PolycubeEnergy::evaluate(const Labeling& labels) const { return make().evaluate(labels); }

namespace {

/// The closest-axis labelling made feasible: faces in conflict with a neighbour (opposite
/// labels across an edge or a vertex, on thin features) take, in face order, the best label
/// compatible with all their neighbours. Returns false when conflicts remain.
bool make_feasible(const LabelingEnergy& energy, Labeling& labels) {
  const auto& offsets = energy.incidence->offsets;
  const auto& neighbours = energy.incidence->neighbour;
  for (int pass = 0; pass < 10; ++pass) {
    bool conflicts = false;
    for (int f = 0; f < energy.n_nodes(); ++f) {
      std::uint8_t blocked = 0;
      bool in_conflict = false;
      for (int k = offsets[static_cast<size_t>(f)]; k < offsets[static_cast<size_t>(f) + 1]; ++k) {
        const int neighbour_label = labels(neighbours[static_cast<size_t>(k)]);
        blocked |= static_cast<std::uint8_t>(1u << opposite_label(neighbour_label));
        in_conflict |= are_opposite(labels(f), neighbour_label);
      }
      if (!in_conflict) continue;
      int best = -1;
      for (int l = 0; l < kNumLabels; ++l)
        if (!(blocked >> l & 1) && (best < 0 || energy.unary(f, l) < energy.unary(f, best))) best = l;
      if (best >= 0) labels(f) = best;
      conflicts = true;
    }
    if (!conflicts) return true;
  }
  return false;
}

}  // namespace

Labeling compute_graphcut_labeling(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                   const GraphCutLabelingOptions& options) {
  const PolycubeEnergy problem(mesh, adjacency, options);
  const LabelingEnergy energy = problem.make();
  // Expansion needs a feasible start: the closest-axis labelling repaired, or else a single
  // label everywhere (always feasible), the one that fits best.
  Labeling labels = compute_closest_axis_labeling(mesh);
  if (!make_feasible(energy, labels)) {
    Eigen::Matrix<double, 1, 6> totals = energy.unary.colwise().sum();
    Eigen::Index best = 0;
    totals.minCoeff(&best);
    labels = Labeling::Constant(mesh.n_faces(), static_cast<int>(best));
  }
  minimize_by_alpha_expansion(energy, labels, {}, options.expansion);
  return labels;
}

Labeling compute_closest_axis_labeling(const TriMesh& mesh) {
  const Eigen::MatrixX3d N = geometry::face_normals(mesh);
  Labeling labels(mesh.n_faces());
  for (int f = 0; f < mesh.n_faces(); ++f) {
    int best = 0;
    double best_dot = -2.0;
    for (int l = 0; l < kNumLabels; ++l) {
      const double d = N.row(f).dot(label_direction(l).transpose());
      if (d > best_dot) best_dot = d, best = l;
    }
    labels(f) = best;
  }
  return labels;
}

}  // namespace polyskel::polycut
