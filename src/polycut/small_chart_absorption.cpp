// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/small_chart_absorption.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <vector>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/chart_analysis.h"
#include "polyskel/polycut/polycube_edge_orientation.h"
#include "polyskel/polycut/turning_points.h"

namespace polyskel::polycut {

void SmallChartAbsorptionOptions::validate() const {
  if (max_faces < 0) throw InvalidInputError("SmallChartAbsorptionOptions.max_faces must be >= 0");
  if (group_max_faces < 0) throw InvalidInputError("SmallChartAbsorptionOptions.group_max_faces must be >= 0");
  if (!(max_area_fraction >= 0.0) || !(group_max_area_fraction >= 0.0))
    throw InvalidInputError("SmallChartAbsorptionOptions area fractions must be >= 0");
}

namespace {

/// Labels of the charts next to the group `charts` (ascending), longest shared boundary first
/// (ties: smaller label).
std::vector<int> neighbour_labels_by_shared_length(const TriMesh& mesh, const ChartAnalysis& analysis,
                                                   const std::vector<int>& charts) {
  auto in_group = [&](int c) { return std::binary_search(charts.begin(), charts.end(), c); };
  std::map<int, double> length_of_label;
  for (int chart : charts)
    for (int b : analysis.chart_boundaries[static_cast<size_t>(chart)]) {
      const ChartBoundary& boundary = analysis.boundaries[static_cast<size_t>(b)];
      const int other = boundary.chart_a == chart ? boundary.chart_b : boundary.chart_a;
      if (in_group(other)) continue;
      double length = 0.0;
      for (size_t i = 0; i + 1 < boundary.vertices.size(); ++i)
        length += (mesh.V.row(boundary.vertices[i + 1]) - mesh.V.row(boundary.vertices[i])).norm();
      length_of_label[analysis.chart_label[static_cast<size_t>(other)]] += length;
    }
  std::vector<std::pair<double, int>> order;
  for (const auto& [label, length] : length_of_label) order.emplace_back(-length, label);
  std::sort(order.begin(), order.end());
  std::vector<int> labels;
  for (const auto& entry : order) labels.push_back(entry.second);
  return labels;
}

/// Area of each chart / the surface's.
std::vector<double> chart_area_fractions(const ChartAnalysis& analysis, const Eigen::VectorXd& face_areas) {
  std::vector<double> area(static_cast<size_t>(analysis.n_charts()), 0.0);
  for (Eigen::Index f = 0; f < face_areas.size(); ++f) area[static_cast<size_t>(analysis.chart_of_face(f))] += face_areas(f);
  const double total = face_areas.sum();
  for (double& x : area) x = total > 0.0 ? x / total : 0.0;
  return area;
}

bool is_small(const ChartAnalysis& analysis, const std::vector<double>& area_fraction, int chart, int max_faces,
              double max_area_fraction) {
  return static_cast<int>(analysis.chart_faces[static_cast<size_t>(chart)].size()) <= max_faces &&
         area_fraction[static_cast<size_t>(chart)] <= max_area_fraction;
}

/// The groups tried for a tiny chart: itself, then with its small neighbours (a tiny box-like
/// bump: its cap alone cannot go, the opposite sides would meet).
std::vector<std::vector<int>> absorption_groups(const ChartAnalysis& analysis, const std::vector<double>& area_fraction,
                                                int chart, const SmallChartAbsorptionOptions& options) {
  std::vector<std::vector<int>> groups{{chart}};
  std::vector<int> group{chart};
  for (int n : analysis.chart_neighbours[static_cast<size_t>(chart)])
    if (is_small(analysis, area_fraction, n, options.group_max_faces, options.group_max_area_fraction)) group.push_back(n);
  std::sort(group.begin(), group.end());
  if (group.size() > 1) groups.push_back(group);
  return groups;
}

}  // namespace

SmallChartAbsorptionStats absorb_small_charts(const TriMesh& mesh, Labeling& labels,
                                              const SmallChartAbsorptionOptions& options) {
  options.validate();
  SmallChartAbsorptionStats stats;
  if (!options.enabled || options.max_faces == 0) return stats;
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(mesh);
  ChartAnalysis analysis = analyze_charts(mesh, adjacency, labels);
  const Eigen::VectorXd face_areas = geometry::face_areas(mesh);
  const Eigen::MatrixX3d face_normals = geometry::face_normals(mesh);
  std::vector<double> area_fraction = chart_area_fractions(analysis, face_areas);
  for (int c = 0; c < analysis.n_charts(); ++c)
    stats.n_candidates += is_small(analysis, area_fraction, c, options.max_faces, options.max_area_fraction) ? 1 : 0;
  if (stats.n_candidates == 0 || !analysis.valid()) return stats;  // an invalid labelling is not ours to change
  int turning_points = count_turning_points(mesh, analysis);
  size_t zero_length_edges = zero_length_boundaries(analysis).size();
  // An absorption may not make a realisable labelling unrealisable (fertility_FE_20k: absorbing
  // an 8-triangle chart left a -Y face that no order of its planes turns as an embedded face).
  const bool realisable = polycube_realisability(mesh, labels).realisable;
  // Each accepted absorption removes a chart, so this ends; candidates are re-read after each.
  std::vector<std::vector<int>> rejected;  // faces of charts already tried without success
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> candidates(static_cast<size_t>(analysis.n_charts()));
    std::iota(candidates.begin(), candidates.end(), 0);
    std::erase_if(candidates, [&](int c) {
      return !is_small(analysis, area_fraction, c, options.max_faces, options.max_area_fraction) ||
             std::find(rejected.begin(), rejected.end(), analysis.chart_faces[static_cast<size_t>(c)]) != rejected.end();
    });
    std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) {
      return analysis.chart_faces[static_cast<size_t>(a)].size() < analysis.chart_faces[static_cast<size_t>(b)].size();
    });
    for (int chart : candidates) {
      const std::vector<int>& faces = analysis.chart_faces[static_cast<size_t>(chart)];
      for (const std::vector<int>& group : absorption_groups(analysis, area_fraction, chart, options)) {
        Vec3 normal = Vec3::Zero();  // area-weighted
        for (int c : group)
          for (int f : analysis.chart_faces[static_cast<size_t>(c)])
            normal += face_areas(f) * face_normals.row(f).transpose();
        for (int label : neighbour_labels_by_shared_length(mesh, analysis, group)) {
          if (normal.dot(label_direction(label)) < 0.0) continue;  // the group would face away from its label
          Labeling trial = labels;
          for (int c : group)
            for (int f : analysis.chart_faces[static_cast<size_t>(c)]) trial(f) = label;
          ChartAnalysis trial_analysis = analyze_charts(mesh, adjacency, trial);
          if (!trial_analysis.valid()) continue;
          const int trial_turning_points = count_turning_points(mesh, trial_analysis);
          if (trial_turning_points > turning_points) continue;
          const size_t trial_zero_length_edges = zero_length_boundaries(trial_analysis).size();
          if (trial_zero_length_edges > zero_length_edges) continue;
          if (realisable && !polycube_realisability(mesh, trial).realisable) continue;
          logger().debug("small charts: chart of {} triangles (label {}) and {} neighbours take label {}", faces.size(),
                         label_name(analysis.chart_label[static_cast<size_t>(chart)]), group.size() - 1, label_name(label));
          labels = std::move(trial);
          analysis = std::move(trial_analysis);
          area_fraction = chart_area_fractions(analysis, face_areas);
          turning_points = trial_turning_points;
          zero_length_edges = trial_zero_length_edges;
          stats.n_absorbed += static_cast<int>(group.size());
          changed = true;
          break;
        }
        if (changed) break;
      }
      if (changed) break;
      rejected.push_back(faces);
    }
  }
  if (stats.n_absorbed > 0)
    logger().info("small charts: {} of {} charts of <= {} triangles absorbed by a neighbour", stats.n_absorbed,
                  stats.n_candidates, options.max_faces);
  return stats;
}

}  // namespace polyskel::polycut
