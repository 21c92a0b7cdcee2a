// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Charts of a polycube labelling as the volumetric stages need them: which plane each
/// surface vertex must lie on, per axis. Private to src/polycut.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut::detail {

struct PolycubeCharts {
  Eigen::VectorXi chart_of_face;  ///< edge-connected components of equal label, numbered by lowest face
  std::vector<int> chart_label;   ///< label of each chart
  std::vector<int> plane_of_chart;///< charts of one axis that share a vertex share a plane
  std::vector<int> plane_axis;    ///< axis (0..2) of each plane
  /// #V x 3: plane the vertex lies on for each axis, -1 when it is free along that axis.
  Eigen::MatrixX3i vertex_plane;
  /// #V: the label of a chart-interior vertex (all incident faces share it), -1 otherwise.
  Eigen::VectorXi interior_label;
  [[nodiscard]] int n_charts() const { return static_cast<int>(chart_label.size()); }
  [[nodiscard]] int n_planes() const { return static_cast<int>(plane_axis.size()); }
};

/// In-plane coordinates of a chart of label `label`: (u, v) with e_u x e_v = the label direction.
std::array<int, 2> chart_plane_axes(int label);

/// A chart boundary chain: the surface path between two corners along which charts `charts[0]`
/// and `charts[1]` (charts[0] < charts[1]) meet; it maps onto one PolyCube edge.
struct PolycubeChain {
  std::array<int, 2> charts{};
  std::vector<int> vertices;  ///< corner, ..., corner
};

/// The chains of the labelling (closed boundary loops without a corner are left out), in a
/// deterministic order (by chart pair, then first vertex).
std::vector<PolycubeChain> polycube_chains(const Eigen::MatrixX3i& F, int n_vertices, const PolycubeCharts& charts);

/// @throws InvalidInputError when the labelling has the wrong size or values, or puts opposite
///   labels on one vertex (no polycube can realise it).
PolycubeCharts analyse_polycube_charts(const Eigen::MatrixX3i& F, int n_vertices, const Labeling& labeling);

}  // namespace polyskel::polycut::detail
