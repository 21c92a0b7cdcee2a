// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Monotonicity of chart boundaries (thesis §2.1.2 and §2.4.2, "Turning points computation").
///
/// A boundary between charts of labels a and b maps to a PolyCube edge along the third axis
/// d; it is monotone when its direction along d never reverses. Two detectors are combined:
/// - the thesis' own: a two-label (positive/negative) segmentation of the boundary's edges,
///   unary cost a Gaussian falloff of the edge direction against d (sigma 0.9), binary cost
///   between consecutive edges a Gaussian of their dot product (sigma 1.2); a chain energy
///   solved exactly by dynamic programming (identical to the graph-cut optimum for two labels);
///   joints between segments are turning points;
/// - the persistence rule of ../shared/tools/polycube_check.py ("coarse"): runs of equal
///   direction sign along d, the smallest run merged away while its extent along d is below
///   `coarse_fraction` of the boundary length.
/// A boundary is non-monotone if either detector finds a turning point: the output then
/// passes the independent checker, and the thesis' criterion as well.

#include <vector>

#include "polyskel/polycut/chart_analysis.h"

namespace polyskel::polycut {

struct TurningPointOptions {
  double unary_sigma = 0.9;        ///< §2.4.2: falloff of the edge/axis dot product
  double binary_sigma = 1.2;       ///< §2.4.2: falloff of consecutive edges' dot product
  double coarse_fraction = 0.01;   ///< persistence threshold, fraction of boundary length
  bool use_graph_cut_rule = true;  ///< thesis detector on
  bool use_persistence_rule = true;///< checker-compatible detector on
};

struct BoundaryMonotonicity {
  int n_turning_points = 0;        ///< max of the enabled detectors
  int n_turning_points_graph_cut = 0;
  int n_turning_points_persistence = 0;
  int n_turning_points_strict = 0; ///< every sign change of a non-flat edge
  std::vector<int> turning_vertices;  ///< mesh vertices where the direction reverses
};

/// Monotonicity of one boundary. Boundaries between opposite labels (axis -1) report 0.
BoundaryMonotonicity analyze_boundary_monotonicity(const TriMesh& mesh, const ChartBoundary& boundary,
                                                   const TurningPointOptions& options = {});

/// All boundaries of an analysis, in order.
std::vector<BoundaryMonotonicity> analyze_monotonicity(const TriMesh& mesh,
                                                       const ChartAnalysis& analysis,
                                                       const TurningPointOptions& options = {});

/// Total turning points of a labelling (n_turning_points summed over its boundaries).
int count_turning_points(const TriMesh& mesh, const ChartAnalysis& analysis, const TurningPointOptions& options = {});

}  // namespace polyskel::polycut
