// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/alpha_expansion.h"

#include <maxflow.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "polyskel/core/error.h"
#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut {

double LabelingEnergy::pair_cost(size_t pair, int label_p, int label_q) const {
  if (label_p == label_q) return 0.0;
  if (are_opposite(label_p, label_q)) return kHardCost;
  return (*pair_weights)[pair];
}

double LabelingEnergy::evaluate(const Eigen::VectorXi& labels) const {
  POLYSKEL_CHECK(!is_subproblem(), "the energy of a sub-problem is not defined on its own");
  double total = 0.0;
  for (int p = 0; p < n_nodes(); ++p) total += unary(p, labels(p));
  for (size_t i = 0; i < pairs->size(); ++i)
    total += pair_cost(i, labels((*pairs)[i][0]), labels((*pairs)[i][1]));
  return total;
}

namespace {

using Graph = maxflow::Graph<double, double, double>;

class ExpansionSolver {
 public:
  ExpansionSolver(const LabelingEnergy& energy, std::span<const std::uint8_t> active)
      : energy_(energy),
        incidence_storage_(energy.incidence ? energy.incidence
                                             : build_pair_incidence(*energy.pairs, *energy.pair_weights, energy.n_nodes())),
        incidence_(*incidence_storage_),
        node_of_(static_cast<size_t>(energy.n_nodes()), -1) {
    if (energy.is_subproblem())
      free_nodes_ = energy.free_nodes;
    else
      for (int p = 0; p < energy.n_nodes(); ++p)
        if (active.empty() || active[static_cast<size_t>(p)]) free_nodes_.push_back(p);
  }

  /// Counts, for every free node, the labels of its pair neighbours in `labels` (the
  /// opposite-label test of every move then costs one lookup instead of a pass over pairs).
  void count_neighbour_labels(const Eigen::VectorXi& labels) {
    neighbour_labels_.assign(free_nodes_.size(), {});
    free_index_.assign(node_of_.size(), -1);
    for (size_t i = 0; i < free_nodes_.size(); ++i) free_index_[static_cast<size_t>(free_nodes_[i])] = static_cast<int>(i);
    for (size_t i = 0; i < free_nodes_.size(); ++i) {
      const int p = free_nodes_[i];
      for (int k = incidence_.offsets[static_cast<size_t>(p)]; k < incidence_.offsets[static_cast<size_t>(p) + 1]; ++k)
        ++neighbour_labels_[i][static_cast<size_t>(labels(incidence_.neighbour[static_cast<size_t>(k)]))];
    }
  }

  /// One expansion move towards `alpha`; returns the (negative) energy change, or 0.
  double expand(int alpha, Eigen::VectorXi& labels) {
    movable_.clear();
    const int anti_alpha = opposite_label(alpha);
    for (size_t i = 0; i < free_nodes_.size(); ++i) {
      const int p = free_nodes_[i];
      if (labels(p) == alpha || labels(p) == anti_alpha) continue;
      if (unary(i, alpha) >= LabelingEnergy::kHardCost) continue;
      if (neighbour_labels_[i][static_cast<size_t>(anti_alpha)] > 0) continue;  // would touch -alpha
      movable_.push_back(p);
    }
    if (movable_.empty()) return 0.0;
    for (size_t i = 0; i < movable_.size(); ++i) node_of_[static_cast<size_t>(movable_[i])] = static_cast<int>(i);

    Graph graph(static_cast<int>(movable_.size()), static_cast<int>(movable_.size()) * 8);
    graph.add_node(static_cast<int>(movable_.size()));
    for (size_t i = 0; i < movable_.size(); ++i) {
      const int p = movable_[i];
      // x_p = 1 (sink side) means "switch to alpha": the source edge is cut and paid.
      const auto free_index = static_cast<size_t>(free_index_[static_cast<size_t>(p)]);
      const double switch_cost = unary(free_index, alpha), keep_cost = unary(free_index, labels(p));
      const double shift = std::min(switch_cost, keep_cost);  // biased costs may be negative
      graph.add_tweights(static_cast<int>(i), switch_cost - shift, keep_cost - shift);
    }
    for (int p : movable_) {
      const int node_p = node_of_[static_cast<size_t>(p)];
      for (int k = incidence_.offsets[static_cast<size_t>(p)]; k < incidence_.offsets[static_cast<size_t>(p) + 1]; ++k) {
        const int q = incidence_.neighbour[static_cast<size_t>(k)];
        const int node_q = node_of_[static_cast<size_t>(q)];
        if (node_q >= 0 && q < p) continue;  // a pair of two movable nodes is added once
        if (node_q < 0) {
          // q keeps its label: the pair is a unary term on p.
          add_unary(graph, node_p, pair_cost(k, alpha, labels(q)) - pair_cost(k, labels(p), labels(q)));
          continue;
        }
        add_pairwise(graph, incidence_.weight[static_cast<size_t>(k)], p, q, node_p, node_q, alpha, labels);
      }
    }
    graph.maxflow();

    changed_.clear();
    for (size_t i = 0; i < movable_.size(); ++i)
      if (graph.what_segment(static_cast<int>(i)) == Graph::SINK) changed_.push_back(movable_[i]);
    for (int p : movable_) node_of_[static_cast<size_t>(p)] = -1;
    if (changed_.empty()) return 0.0;
    const double change = energy_change(changed_, alpha, labels);
    if (!(change < 0.0)) return 0.0;
    for (int p : changed_) relabel(p, alpha, labels);
    return change;
  }

  /// E(after) - E(before) when the nodes of `changed` switch to alpha: their unaries and the
  /// pairs they belong to (a pair of two changed nodes counted once).
  double energy_change(const std::vector<int>& changed, int alpha, const Eigen::VectorXi& labels) {
    for (int p : changed) node_of_[static_cast<size_t>(p)] = 0;  // mark as changed
    double delta = 0.0;
    for (int p : changed) {
      const auto free_index = static_cast<size_t>(free_index_[static_cast<size_t>(p)]);
      delta += unary(free_index, alpha) - unary(free_index, labels(p));
      for (int k = incidence_.offsets[static_cast<size_t>(p)]; k < incidence_.offsets[static_cast<size_t>(p) + 1]; ++k) {
        const int q = incidence_.neighbour[static_cast<size_t>(k)];
        const bool q_changed = node_of_[static_cast<size_t>(q)] == 0;
        if (q_changed && q < p) continue;
        const int lq_after = q_changed ? alpha : labels(q);
        delta += pair_cost(k, alpha, lq_after) - pair_cost(k, labels(p), labels(q));
      }
    }
    for (int p : changed) node_of_[static_cast<size_t>(p)] = -1;
    // A relative tolerance keeps round-off from accepting moves that change nothing.
    return delta < -1e-12 ? delta : 0.0;
  }

 private:
  /// The unary cost of the i-th free node.
  [[nodiscard]] double unary(size_t i, int label) const {
    return energy_.unary(energy_.is_subproblem() ? static_cast<Eigen::Index>(i) : free_nodes_[i], label);
  }

  /// LabelingEnergy::pair_cost of the pair at incidence slot k.
  [[nodiscard]] double pair_cost(int k, int label_p, int label_q) const {
    if (label_p == label_q) return 0.0;
    if (are_opposite(label_p, label_q)) return LabelingEnergy::kHardCost;
    return incidence_.weight[static_cast<size_t>(k)];
  }

  /// labels(p) = label, keeping the neighbour label counts of p's free neighbours.
  void relabel(int p, int label, Eigen::VectorXi& labels) {
    const auto before = static_cast<size_t>(labels(p));
    for (int k = incidence_.offsets[static_cast<size_t>(p)]; k < incidence_.offsets[static_cast<size_t>(p) + 1]; ++k) {
      const int q = free_index_[static_cast<size_t>(incidence_.neighbour[static_cast<size_t>(k)])];
      if (q < 0) continue;
      --neighbour_labels_[static_cast<size_t>(q)][before];
      ++neighbour_labels_[static_cast<size_t>(q)][static_cast<size_t>(label)];
    }
    labels(p) = label;
  }

  /// Pair of two movable nodes. Neither is labelled alpha's opposite nor touches such a
  /// node (see expand), so switching never violates the opposite-label rule and only the
  /// Potts part remains, submodular for any current labelling [BVZ01]:
  /// E = e00 + (e10 - e00) x_p + (e11 - e10) x_q + (e01 + e10 - e00 - e11) (1 - x_p) x_q.
  void add_pairwise(Graph& graph, double w, int p, int q, int node_p, int node_q, int alpha,
                    const Eigen::VectorXi& labels) const {
    const int lp = labels(p), lq = labels(q);
    // Keeping an opposite pair (an infeasible start) costs K; either switch removes it.
    const double e00 = are_opposite(lp, lq) ? LabelingEnergy::kHardCost : (lp != lq ? w : 0.0);
    const double e01 = lp != alpha ? w : 0.0, e10 = alpha != lq ? w : 0.0;
    // Truncate e00 when the start is infeasible so the move stays submodular.
    const double a = std::min(e00, e01 + e10);
    add_unary(graph, node_p, e10 - a);
    add_unary(graph, node_q, -e10);
    const double coupling = e01 + e10 - a;
    if (coupling > 0.0) graph.add_edge(node_p, node_q, coupling, 0.0);
  }
  static void add_unary(Graph& graph, int node, double cost_if_switched) {
    if (cost_if_switched > 0.0)
      graph.add_tweights(node, cost_if_switched, 0.0);
    else
      graph.add_tweights(node, 0.0, -cost_if_switched);
  }

  const LabelingEnergy& energy_;
  std::shared_ptr<const PairIncidence> incidence_storage_;
  const PairIncidence& incidence_;
  std::vector<int> node_of_;
  std::vector<int> free_nodes_;
  std::vector<int> free_index_;  ///< node -> index in free_nodes_, -1 when fixed
  std::vector<std::array<int, kNumLabels>> neighbour_labels_;  ///< per free node, pair neighbours per label
  std::vector<int> movable_;
  std::vector<int> changed_;
};

}  // namespace

std::shared_ptr<const PairIncidence> build_pair_incidence(const LabelingEnergy::Pairs& pairs,
                                                          const std::vector<double>& weights, int n_nodes) {
  POLYSKEL_CHECK(weights.size() == pairs.size(), "one weight per pair expected");
  auto result = std::make_shared<PairIncidence>();
  auto& [offsets, neighbour, weight] = *result;
  offsets.assign(static_cast<size_t>(n_nodes) + 1, 0);
  for (const auto& pq : pairs) ++offsets[static_cast<size_t>(pq[0]) + 1], ++offsets[static_cast<size_t>(pq[1]) + 1];
  for (int i = 0; i < n_nodes; ++i) offsets[static_cast<size_t>(i) + 1] += offsets[static_cast<size_t>(i)];
  neighbour.resize(static_cast<size_t>(offsets.back()));
  weight.resize(neighbour.size());
  std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
  for (size_t i = 0; i < pairs.size(); ++i)
    for (int side = 0; side < 2; ++side) {
      const auto slot = static_cast<size_t>(cursor[static_cast<size_t>(pairs[i][side])]++);
      neighbour[slot] = pairs[i][1 - side];
      weight[slot] = weights[i];
    }
  return result;
}

AlphaExpansionStats minimize_by_alpha_expansion(const LabelingEnergy& energy,
                                                Eigen::VectorXi& labels,
                                                std::span<const std::uint8_t> active,
                                                const AlphaExpansionOptions& options) {
  POLYSKEL_CHECK(labels.size() == energy.n_nodes(), "labelling size mismatch");
  POLYSKEL_CHECK(!energy.is_subproblem() || (active.empty() && energy.unary.rows() ==
                                                                   static_cast<Eigen::Index>(energy.free_nodes.size())),
                 "a sub-problem has one unary row per free node and no active mask");
  POLYSKEL_CHECK(energy.pairs && energy.pair_weights && energy.pairs->size() == energy.pair_weights->size(),
                 "pair weights size mismatch");
  AlphaExpansionStats stats;
  ExpansionSolver solver(energy, active);
  solver.count_neighbour_labels(labels);
  for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
    ++stats.sweeps;
    double gain = 0.0;
    for (int alpha = 0; alpha < kNumLabels; ++alpha) {
      const double change = solver.expand(alpha, labels);
      if (change < 0.0) {
        gain -= change;
        ++stats.moves_accepted;
      }
    }
    stats.energy_decrease += gain;
    if (gain <= 0.0 || gain <= options.relative_tolerance * stats.energy_decrease) break;
  }
  return stats;
}

}  // namespace polyskel::polycut
