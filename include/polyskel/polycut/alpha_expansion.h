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

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace polyskel::polycut {

/// The energy E(L) = sum_p U(p, L_p) + sum_{pq} w_pq [L_p != L_q] + K [L_p, L_q opposite].
struct LabelingEnergy {
  Eigen::Matrix<double, Eigen::Dynamic, 6> unary;  ///< #nodes x 6 (forbidden labels: kHardCost)
  std::vector<std::array<int, 2>> pairs;           ///< node pairs that must not be opposite
  std::vector<double> pair_weights;                ///< Potts weight per pair (0: constraint only)

  /// Cost standing for "infinite": far above any reachable energy, far below overflow.
  static constexpr double kHardCost = 1e9;

  [[nodiscard]] int n_nodes() const { return static_cast<int>(unary.rows()); }
  [[nodiscard]] double pair_cost(size_t pair, int label_p, int label_q) const;
  [[nodiscard]] double evaluate(const Eigen::VectorXi& labels) const;
};

struct AlphaExpansionOptions {
  int max_sweeps = 8;            ///< full cycles over the six labels
  double relative_tolerance = 1e-9;  ///< stop when a sweep lowers E by less than this fraction
};

struct AlphaExpansionStats {
  int sweeps = 0;
  int moves_accepted = 0;
  double initial_energy = 0.0;
  double final_energy = 0.0;
};

/// Minimises `energy` by alpha-expansion, starting from and overwriting `labels`.
/// Only nodes with active[p] != 0 may change (empty span: all nodes); the others act as
/// boundary conditions. Deterministic.
AlphaExpansionStats minimize_by_alpha_expansion(const LabelingEnergy& energy,
                                                Eigen::VectorXi& labels,
                                                std::span<const std::uint8_t> active = {},
                                                const AlphaExpansionOptions& options = {});

}  // namespace polyskel::polycut
