// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Multi-label alpha-expansion [BVZ01] over a max-flow solver [BK04] (Debian's
/// libmaxflow), for the six-label PolyCube problems of thesis §2.4.1: unary costs, a Potts
/// term weighted per pair, and a hard rule that paired nodes never take opposite labels.
///
/// A move towards alpha leaves in place the nodes labelled -alpha and their pair neighbours,
/// so it can never create an opposite pair and reduces to a Potts expansion, always
/// submodular and solved exactly by one max-flow [KZ04] (the only moves given up are whole
/// regions flipping to their opposite label, never useful on PolyCube energies). Hard
/// constraints thus never enter the flow network as huge capacities, which is what keeps
/// each move at a few milliseconds. An infeasible start (after freezing charts of another
/// branch) is handled by truncation, and a move is accepted only if it lowers the energy.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace polyskel::polycut {

/// Pairs per node in CSR form: node p's pairs are the slots k in [offsets[p], offsets[p+1]),
/// neighbour[k] the pair's other node and weight[k] its Potts weight (copied out of the pair
/// arrays so the hot loops of a move never chase them: on a 92K-face mesh the weight lookup
/// through the pair index alone was a fifth of the expansion's own time, cache misses).
struct PairIncidence {
  std::vector<int> offsets;     ///< #nodes + 1
  std::vector<int> neighbour;   ///< the pair's other node
  std::vector<double> weight;   ///< the pair's Potts weight
};

/// The energy E(L) = sum_p U(p, L_p) + sum_{pq} w_pq [L_p != L_q] + K [L_p, L_q opposite].
///
/// A sub-problem (a local re-cut) lists its free nodes: only they may change, the others are
/// boundary conditions, and `unary` holds the free nodes' rows only, so building and solving a
/// re-cut of a few hundred faces costs nothing in the size of the mesh.
struct LabelingEnergy {
  using Pairs = std::vector<std::array<int, 2>>;
  /// #nodes x 6, or #free_nodes x 6 for a sub-problem (forbidden labels: kHardCost).
  Eigen::Matrix<double, Eigen::Dynamic, 6> unary;
  /// Sub-problem only: the free nodes, ascending (unary row i is free_nodes[i]'s), and the
  /// number of nodes of the whole problem.
  std::vector<int> free_nodes;
  int n_all_nodes = 0;
  /// Node pairs that must not be opposite, and their Potts weights (0: constraint only);
  /// shared, since the many energies of one hill climbing differ only in their unaries.
  std::shared_ptr<const Pairs> pairs;
  std::shared_ptr<const std::vector<double>> pair_weights;
  /// Pairs per node (with the weights above); built on demand when null.
  std::shared_ptr<const PairIncidence> incidence;

  /// Cost standing for "infinite": far above any reachable energy, far below overflow.
  static constexpr double kHardCost = 1e9;

  [[nodiscard]] bool is_subproblem() const { return !free_nodes.empty(); }
  [[nodiscard]] int n_nodes() const { return is_subproblem() ? n_all_nodes : static_cast<int>(unary.rows()); }
  [[nodiscard]] double pair_cost(size_t pair, int label_p, int label_q) const;
  /// E(labels); whole problems only.
  [[nodiscard]] double evaluate(const Eigen::VectorXi& labels) const;
};

/// Builds the per-node pair incidence of `pairs` and their `weights` (for
/// LabelingEnergy::incidence).
std::shared_ptr<const PairIncidence> build_pair_incidence(const LabelingEnergy::Pairs& pairs,
                                                          const std::vector<double>& weights, int n_nodes);

struct AlphaExpansionOptions {
  int max_sweeps = 8;            ///< full cycles over the six labels
  double relative_tolerance = 1e-6;  ///< stop when a sweep gains less than this fraction of the total gain
};

struct AlphaExpansionStats {
  int sweeps = 0;
  int moves_accepted = 0;
  double energy_decrease = 0.0;  ///< E(start) - E(end) >= 0
};

/// Minimises `energy` by alpha-expansion, starting from and overwriting `labels`.
/// Only nodes with active[p] != 0 may change (empty span: all nodes; a sub-problem: its free
/// nodes, and `active` must be empty); the others act as boundary conditions. Deterministic.
AlphaExpansionStats minimize_by_alpha_expansion(const LabelingEnergy& energy,
                                                Eigen::VectorXi& labels,
                                                std::span<const std::uint8_t> active = {},
                                                const AlphaExpansionOptions& options = {});

}  // namespace polyskel::polycut
