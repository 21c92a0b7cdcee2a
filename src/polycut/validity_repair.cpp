// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/validity_repair.h"

#include <algorithm>
#include <array>

#include "polyskel/polycut/labeling_constraints.h"

namespace polyskel::polycut {

namespace {

/// The label covering most faces of the one-ring of v (ties: the lower label).
int prevalent_label(const geometry::MeshAdjacency& adjacency, const Labeling& labels, int v,
                    std::uint8_t permitted) {
  std::array<int, kNumLabels> count{};
  for (int f : adjacency.vertex_faces.row(v)) ++count[static_cast<size_t>(labels(f))];
  int best = -1;
  for (int l = 0; l < kNumLabels; ++l)
    if ((permitted >> l & 1) && (best < 0 || count[static_cast<size_t>(l)] > count[static_cast<size_t>(best)])) best = l;
  return best;
}

}  // namespace

ValidityRepairStats repair_validity(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                    const PolycubeEnergy& problem, Labeling& labels,
                                    const std::vector<std::uint8_t>& allowed,
                                    const ValidityRepairOptions& options) {
  ValidityRepairStats stats;
  const auto permanent = [&](int f) { return allowed.empty() ? kAllLabels : allowed[static_cast<size_t>(f)]; };
  for (int round = 0; round < options.max_rounds; ++round) {
    const ChartAnalysis analysis = analyze_charts(mesh, adjacency, labels);
    if (analysis.valid()) {
      stats.valid = true;
      return stats;
    }
    ++stats.rounds;
    std::vector<std::uint8_t> masks(static_cast<size_t>(mesh.n_faces()));
    for (int f = 0; f < mesh.n_faces(); ++f) masks[static_cast<size_t>(f)] = permanent(f);
    std::vector<int> seeds;

    for (int v : analysis.corners) {
      if (analysis.boundary_valence[static_cast<size_t>(v)] == 3) continue;
      std::uint8_t permitted = kAllLabels;
      for (int f : adjacency.vertex_faces.row(v)) permitted &= permanent(f);
      const int label = prevalent_label(adjacency, labels, v, permitted);
      if (label < 0) continue;
      for (int f : adjacency.vertex_faces.row(v)) {
        masks[static_cast<size_t>(f)] = static_cast<std::uint8_t>(1u << label);
        seeds.push_back(f);
      }
      ++stats.corners_split;
    }
    for (int c = 0; c < analysis.n_charts(); ++c) {
      const auto& neighbours = analysis.chart_neighbours[static_cast<size_t>(c)];
      bool opposite = false;
      for (int d : neighbours)
        opposite |= are_opposite(analysis.chart_label[static_cast<size_t>(c)], analysis.chart_label[static_cast<size_t>(d)]);
      if (neighbours.size() >= 4 && !opposite) continue;
      const auto bit = static_cast<std::uint8_t>(1u << analysis.chart_label[static_cast<size_t>(c)]);
      for (int f : analysis.chart_faces[static_cast<size_t>(c)]) {
        if ((masks[static_cast<size_t>(f)] & ~bit) == 0) continue;  // frozen: leave it
        masks[static_cast<size_t>(f)] &= static_cast<std::uint8_t>(~bit);
        seeds.push_back(f);
      }
      ++stats.charts_merged;
    }
    if (seeds.empty()) break;  // only vertex-only opposite contacts left: nothing local to do
    const auto region = grow_face_region(mesh, adjacency, seeds, options.region_rings);
    relabel_region(problem, labels, region, nullptr, &masks);
  }
  stats.valid = analyze_charts(mesh, adjacency, labels).valid();
  return stats;
}

}  // namespace polyskel::polycut
