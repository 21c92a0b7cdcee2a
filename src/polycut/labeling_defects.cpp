// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/labeling_defects.h"

#include <algorithm>

#include "polyskel/polycut/polycube_edge_orientation.h"

namespace polyskel::polycut {

namespace {

void count_zero_length_edges(const ChartAnalysis& analysis, LabelingDefects& defects) {
  for (int b : zero_length_boundaries(analysis)) {
    BoundaryDefects& boundary = defects.boundaries[static_cast<size_t>(b)];
    const auto& chain = analysis.boundaries[static_cast<size_t>(b)].vertices;
    boundary.zero_length = true;
    ++boundary.count;
    boundary.sites.push_back(chain[chain.size() / 2]);
    ++defects.n_zero_length_edges;
  }
}

void count_unrealisable_faces(const TriMesh& mesh, const ChartAnalysis& analysis, const DefectKinds& kinds,
                              LabelingDefects& defects) {
  Labeling labels(mesh.n_faces());
  for (int f = 0; f < mesh.n_faces(); ++f)
    labels(f) = analysis.chart_label[static_cast<size_t>(analysis.chart_of_face(f))];
  const PolycubeRealisability r = polycube_realisability(mesh, labels, kinds.realisability_node_budget);
  if (r.realisable) return;
  // Undecided within the budget counts as one defect at least, so it is never "solved".
  defects.n_unrealisable = std::max(1, r.n_bad_faces + r.n_bad_corners);
  defects.unrealisable_sites = r.defect_sites;
  for (int f : r.mirrored_face_triangles) defects.mirrored_charts.push_back(analysis.chart_of_face(f));
}

}  // namespace

LabelingDefects find_labeling_defects(const TriMesh& mesh, const ChartAnalysis& analysis,
                                      const TurningPointOptions& options, const DefectKinds& kinds) {
  LabelingDefects defects;
  defects.monotonicity = analyze_monotonicity(mesh, analysis, options);
  defects.boundaries.resize(analysis.boundaries.size());
  for (size_t b = 0; b < analysis.boundaries.size(); ++b) {
    const BoundaryMonotonicity& m = defects.monotonicity[b];
    defects.boundaries[b].count = m.n_turning_points;
    defects.boundaries[b].sites = m.turning_vertices;
    defects.n_turning_points += m.n_turning_points;
  }
  if (kinds.zero_length_edges) count_zero_length_edges(analysis, defects);
  if (kinds.unrealisable_faces && analysis.valid()) count_unrealisable_faces(mesh, analysis, kinds, defects);
  return defects;
}

}  // namespace polyskel::polycut
