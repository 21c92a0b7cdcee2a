// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/labeling_defects.h"

namespace polyskel::polycut {

LabelingDefects find_labeling_defects(const TriMesh& mesh, const ChartAnalysis& analysis,
                                      const TurningPointOptions& options, bool include_zero_length_edges) {
  LabelingDefects defects;
  defects.monotonicity = analyze_monotonicity(mesh, analysis, options);
  defects.boundaries.resize(analysis.boundaries.size());
  for (size_t b = 0; b < analysis.boundaries.size(); ++b) {
    const BoundaryMonotonicity& m = defects.monotonicity[b];
    defects.boundaries[b].count = m.n_turning_points;
    defects.boundaries[b].sites = m.turning_vertices;
    defects.n_turning_points += m.n_turning_points;
  }
  if (!include_zero_length_edges) return defects;
  for (int b : zero_length_boundaries(analysis)) {
    BoundaryDefects& boundary = defects.boundaries[static_cast<size_t>(b)];
    const auto& chain = analysis.boundaries[static_cast<size_t>(b)].vertices;
    boundary.zero_length = true;
    ++boundary.count;
    boundary.sites.push_back(chain[chain.size() / 2]);
    ++defects.n_zero_length_edges;
  }
  return defects;
}

}  // namespace polyskel::polycut
