// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Iterative local search via hill climbing, thesis §2.4.2 (PolyCut, ACM TOG 2013).
///
/// Six branches {X,Y,Z} x {less, more} each add a bias of +-delta to the fidelity of the two
/// labels of their axis within a radius of every active turning point, then re-run the graph
/// cut there. Charts that are valid with all-monotone boundaries are frozen: their triangles
/// keep their label, and triangles sharing an edge or a vertex with them may take neither
/// that label nor its opposite. Communication between branches:
/// - fast: newly frozen charts are frozen in every branch; branches otherwise independent;
/// - restart: when a chart is frozen or split in some branch, every branch restarts from
///   that branch's labelling and bias;
/// - auto: fast, then restart from the best state once fast stalls.
/// The search ends when a branch is valid with no turning point, or at the iteration or time
/// cap with `converged = false`. Beyond the thesis, with `zero_length_edges_are_defects` a
/// zero-length PolyCube edge counts as a defect like a turning point (labeling_defects.h):
/// biased around, never frozen, and a labelling that has one is not solved; likewise, with
/// `unrealisable_faces_are_defects`, the faces and corners no plane order embeds, at the
/// corners that make them wrong (the charts there are never frozen, and on a stall the
/// smallest chart at each such corner is dissolved).

#include <cstdint>
#include <string>
#include <vector>

#include "polyskel/core/progress.h"
#include "polyskel/polycut/boundary_straightening.h"
#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/graphcut_labeling.h"
#include "polyskel/polycut/turning_points.h"

namespace polyskel::polycut {

enum class HillClimbingStrategy { Fast, Restart, Auto };

struct HillClimbingOptions {
  /// delta of §2.4.2: additive fidelity bias per step. The thesis uses 0.01 and says larger
  /// values speed the search up; measured here, 0.05 labels the bunny in 10 iterations (1.9 s)
  /// where 0.01 needs 320 (17.9 s) for an equally valid, monotone result.
  double bias_delta = 0.05;
  double bias_radius_rel = 0.05;       ///< §2.4.2: bias radius, fraction of the bbox diagonal
  HillClimbingStrategy strategy = HillClimbingStrategy::Auto;
  int max_iterations = 600;            ///< iteration cap (thesis: "a few dozen to a few hundred")
  /// Wall-clock cap: a safety net set above what the iteration cap takes on a 20-30K mesh,
  /// so that on such meshes the iteration cap decides and the result does not depend on the
  /// machine's speed or load (the labelling is deterministic unless this cap fires).
  double max_seconds = 300.0;
  /// auto: iterations without progress before thawing the frozen charts around the turning
  /// points left and restarting every branch from the best one (beyond the thesis).
  int stall_iterations = 30;
  /// Beyond the thesis: every this many stalls (auto strategy), all frozen charts are released
  /// instead of those near the turning points left.
  int full_thaw_every_stalls = 3;
  /// Beyond the thesis: the accumulated bias of a face is clamped to [-max_bias, max_bias],
  /// the range of the fidelity term itself, so that a turning point that resists does not
  /// end up drowning the compactness term (which would shatter the region into slivers).
  /// For c > 3, delta and max_bias are multiplied by c / 3: E / (c / 3) is the energy at c = 3
  /// with a weaker fidelity, so the bias keeps its meaning against the compactness
  /// (measured: the bunny at c = 17 stalled at one turning point with unscaled biases).
  double max_bias = 1.0;
  /// Beyond the thesis: charts narrower than this many mean edge lengths (2 area / perimeter)
  /// are never frozen; see HillClimber::is_sliver. 0 freezes every good chart, as the thesis.
  double min_frozen_width_edges = 2.0;
  TurningPointOptions turning_points;  ///< monotonicity detector
  /// Beyond the thesis: at the start, on a stall and at the end, the best branch's turning
  /// points are straightened away (boundary_straightening.h). Off: the thesis' search alone.
  bool straighten_boundaries = true;
  BoundaryStraighteningOptions straightening;
  /// Beyond the thesis: count zero-length PolyCube edges as defects (labeling_defects.h).
  /// Off here (the thesis' search); the labelling pipeline turns it on for a second search
  /// when the first one ends on such an edge.
  bool zero_length_edges_are_defects = false;
  /// Beyond the thesis: count the faces and corners no PolyCube can embed as defects
  /// (labeling_defects.h), for a third search when the second ends on such a labelling.
  bool unrealisable_faces_are_defects = false;
  /// Experimental: after each branch's re-cut, a light straightening (two-chart moves only,
  /// radius 3 and 6 edges), since the re-cut at the plain compactness reverts straightened
  /// boundaries to their wiggles.
  bool straighten_in_steps = false;
};

struct HillClimbingResult {
  Labeling labels;
  bool converged = false;      ///< valid with no defect left
  int iterations = 0;
  int n_frozen_charts = 0;
  int n_restarts = 0;
  int n_thawed_charts = 0;     ///< frozen charts released again after stalls (auto strategy)
  int n_dissolved_charts = 0;  ///< small charts at stubborn turning points merged away (auto)
  bool used_restart = false;   ///< the restartable strategy ran
  int n_straightened = 0;      ///< defects removed by boundary straightening
  int n_flipped_charts = 0;    ///< mirrored charts facing away from their label given the other one
  std::string stop_reason;
};

/// Hill-climbs from `initial` (ideally valid). Deterministic for any thread count.
HillClimbingResult hill_climb_labeling(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                       const PolycubeEnergy& problem, const Labeling& initial,
                                       const HillClimbingOptions& options = {},
                                       const ProgressCallback& progress = {});

}  // namespace polyskel::polycut
