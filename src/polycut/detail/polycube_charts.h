// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Charts of a polycube labelling as the volumetric stages need them: which plane each
/// surface vertex must lie on, per axis. Private to src/polycut.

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

/// @throws InvalidInputError when the labelling has the wrong size or values, or puts opposite
///   labels on one vertex (no polycube can realise it).
PolycubeCharts analyse_polycube_charts(const Eigen::MatrixX3i& F, int n_vertices, const Labeling& labeling);

}  // namespace polyskel::polycut::detail
