// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/chart_analysis.h"

#include <algorithm>
#include <numeric>
#include <span>

#include "polyskel/core/error.h"

namespace polyskel::polycut {

namespace {

Eigen::VectorXi label_components(const geometry::MeshAdjacency& adjacency, const Labeling& labels,
                                 int& n_charts) {
  const int n_faces = static_cast<int>(labels.size());
  Eigen::VectorXi chart = Eigen::VectorXi::Constant(n_faces, -1);
  std::vector<int> stack;
  n_charts = 0;
  for (int seed = 0; seed < n_faces; ++seed) {
    if (chart(seed) >= 0) continue;
    chart(seed) = n_charts;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int g = adjacency.face_faces(f, k);
        if (g >= 0 && chart(g) < 0 && labels(g) == labels(f)) {
          chart(g) = n_charts;
          stack.push_back(g);
        }
      }
    }
    ++n_charts;
  }
  return chart;
}

void sort_unique(std::vector<int>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

/// Walks the boundary edges into chains (see the header for the splitting rule).
void trace_boundaries(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                      ChartAnalysis& analysis, const std::vector<int>& boundary_edges) {
  const int n_vertices = mesh.n_vertices();
  // Boundary edges per vertex, in CSR form (one allocation, not one per vertex: this runs
  // for every candidate move of the labelling search). boundary_valence is the row size.
  std::vector<int> offsets(static_cast<size_t>(n_vertices) + 1, 0);
  for (int v = 0; v < n_vertices; ++v)
    offsets[static_cast<size_t>(v) + 1] = offsets[static_cast<size_t>(v)] + analysis.boundary_valence[static_cast<size_t>(v)];
  std::vector<int> incident_edges(static_cast<size_t>(offsets.back()));
  {
    std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
    for (int e : boundary_edges)
      for (int side = 0; side < 2; ++side)
        incident_edges[static_cast<size_t>(cursor[static_cast<size_t>(adjacency.edges(e, side))]++)] = e;
  }
  auto incident = [&](int v) {
    return std::span<const int>(incident_edges.data() + offsets[static_cast<size_t>(v)],
                                incident_edges.data() + offsets[static_cast<size_t>(v) + 1]);
  };
  auto is_node = [&](int v) {
    const auto n = incident(v).size();
    return (n > 0 && n != 2) || analysis.vertex_charts.row_size(v) >= 3;
  };
  std::vector<char> used(static_cast<size_t>(adjacency.n_edges()), 0);
  auto other_end = [&](int e, int v) { return adjacency.edges(e, 0) == v ? adjacency.edges(e, 1) : adjacency.edges(e, 0); };
  auto charts_of_edge = [&](int e) {
    const auto faces = adjacency.edge_faces.row(e);
    const int a = analysis.chart_of_face(faces[0]), b = analysis.chart_of_face(faces[1]);
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  auto walk = [&](int start_vertex, int first_edge, bool loop) {
    ChartBoundary boundary;
    std::tie(boundary.chart_a, boundary.chart_b) = charts_of_edge(first_edge);
    boundary.loop = loop;
    boundary.vertices.push_back(start_vertex);
    int v = start_vertex, e = first_edge;
    while (true) {
      used[static_cast<size_t>(e)] = 1;
      boundary.edges.push_back(e);
      v = other_end(e, v);
      boundary.vertices.push_back(v);
      if (v == start_vertex || is_node(v)) break;
      const auto at_v = incident(v);
      e = at_v[0] == e ? at_v[1] : at_v[0];
      if (used[static_cast<size_t>(e)]) break;
    }
    const int la = analysis.chart_label[static_cast<size_t>(boundary.chart_a)];
    const int lb = analysis.chart_label[static_cast<size_t>(boundary.chart_b)];
    boundary.axis = label_axis(la) == label_axis(lb) ? -1 : 3 - label_axis(la) - label_axis(lb);
    analysis.boundaries.push_back(std::move(boundary));
  };
  // Open chains start at nodes; in vertex then edge order, so the output is deterministic.
  for (int v = 0; v < n_vertices; ++v) {
    if (!is_node(v)) continue;
    for (int e : incident(v))
      if (!used[static_cast<size_t>(e)]) walk(v, e, false);
  }
  for (int e : boundary_edges)
    if (!used[static_cast<size_t>(e)]) walk(adjacency.edges(e, 0), e, true);
}

}  // namespace

ChartAnalysis analyze_charts(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                             const Labeling& labels) {
  POLYSKEL_CHECK(labels.size() == mesh.n_faces(), "one label per face expected");
  ChartAnalysis analysis;
  int n_charts = 0;
  analysis.chart_of_face = label_components(adjacency, labels, n_charts);
  analysis.chart_label.assign(static_cast<size_t>(n_charts), 0);
  analysis.chart_faces.assign(static_cast<size_t>(n_charts), {});
  {
    std::vector<int> chart_sizes(static_cast<size_t>(n_charts), 0);
    for (int f = 0; f < mesh.n_faces(); ++f) ++chart_sizes[static_cast<size_t>(analysis.chart_of_face(f))];
    for (int c = 0; c < n_charts; ++c) analysis.chart_faces[static_cast<size_t>(c)].reserve(static_cast<size_t>(chart_sizes[static_cast<size_t>(c)]));
  }
  for (int f = 0; f < mesh.n_faces(); ++f) {
    analysis.chart_label[static_cast<size_t>(analysis.chart_of_face(f))] = labels(f);
    analysis.chart_faces[static_cast<size_t>(analysis.chart_of_face(f))].push_back(f);
  }

  // Vertex -> charts.
  auto& vc = analysis.vertex_charts;
  vc.offsets.assign(1, 0);
  vc.indices.clear();
  vc.indices.reserve(adjacency.vertex_faces.indices.size());
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const auto begin = vc.indices.size();
    for (int f : adjacency.vertex_faces.row(v)) {
      const int c = analysis.chart_of_face(f);
      if (std::find(vc.indices.begin() + static_cast<long>(begin), vc.indices.end(), c) == vc.indices.end())
        vc.indices.push_back(c);
    }
    std::sort(vc.indices.begin() + static_cast<long>(begin), vc.indices.end());
    vc.offsets.push_back(static_cast<int>(vc.indices.size()));
  }

  // Boundary edges and edge adjacency.
  std::vector<int> boundary_edges;
  analysis.boundary_valence.assign(static_cast<size_t>(mesh.n_vertices()), 0);
  analysis.chart_neighbours.assign(static_cast<size_t>(n_charts), {});
  for (int e = 0; e < adjacency.n_edges(); ++e) {
    const auto faces = adjacency.edge_faces.row(e);
    if (faces.size() != 2) continue;
    const int a = analysis.chart_of_face(faces[0]), b = analysis.chart_of_face(faces[1]);
    if (a == b) continue;
    boundary_edges.push_back(e);
    ++analysis.boundary_valence[static_cast<size_t>(adjacency.edges(e, 0))];
    ++analysis.boundary_valence[static_cast<size_t>(adjacency.edges(e, 1))];
    analysis.chart_neighbours[static_cast<size_t>(a)].push_back(b);
    analysis.chart_neighbours[static_cast<size_t>(b)].push_back(a);
  }
  for (auto& neighbours : analysis.chart_neighbours) sort_unique(neighbours);

  // Validity counts.
  for (int c = 0; c < n_charts; ++c) {
    const auto& neighbours = analysis.chart_neighbours[static_cast<size_t>(c)];
    if (neighbours.size() < 4) ++analysis.n_charts_with_few_neighbours;
    for (int d : neighbours)
      if (c < d && are_opposite(analysis.chart_label[static_cast<size_t>(c)], analysis.chart_label[static_cast<size_t>(d)]))
        ++analysis.n_opposite_edge_adjacencies;
  }
  std::vector<std::pair<int, int>> vertex_only_opposite;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const auto charts = analysis.vertex_charts.row(v);
    if (charts.size() >= 3) {
      analysis.corners.push_back(v);
      if (analysis.boundary_valence[static_cast<size_t>(v)] != 3) ++analysis.n_corners_bad_valence;
    }
    for (size_t i = 0; i < charts.size(); ++i)
      for (size_t j = i + 1; j < charts.size(); ++j) {
        const int a = charts[i], b = charts[j];
        if (!are_opposite(analysis.chart_label[static_cast<size_t>(a)], analysis.chart_label[static_cast<size_t>(b)])) continue;
        const auto& na = analysis.chart_neighbours[static_cast<size_t>(a)];
        if (!std::binary_search(na.begin(), na.end(), b)) vertex_only_opposite.emplace_back(a, b);
      }
  }
  std::sort(vertex_only_opposite.begin(), vertex_only_opposite.end());
  vertex_only_opposite.erase(std::unique(vertex_only_opposite.begin(), vertex_only_opposite.end()),
                             vertex_only_opposite.end());
  analysis.n_opposite_vertex_adjacencies = static_cast<int>(vertex_only_opposite.size());

  trace_boundaries(mesh, adjacency, analysis, boundary_edges);
  analysis.chart_boundaries.assign(static_cast<size_t>(n_charts), {});
  for (int b = 0; b < static_cast<int>(analysis.boundaries.size()); ++b) {
    analysis.chart_boundaries[static_cast<size_t>(analysis.boundaries[static_cast<size_t>(b)].chart_a)].push_back(b);
    analysis.chart_boundaries[static_cast<size_t>(analysis.boundaries[static_cast<size_t>(b)].chart_b)].push_back(b);
  }
  return analysis;
}

std::vector<int> zero_length_boundaries(const ChartAnalysis& analysis) {
  std::vector<int> result;
  for (int b = 0; b < static_cast<int>(analysis.boundaries.size()); ++b) {
    const ChartBoundary& boundary = analysis.boundaries[static_cast<size_t>(b)];
    if (boundary.loop || boundary.axis < 0) continue;
    const auto first = analysis.vertex_charts.row(boundary.vertices.front());
    const auto last = analysis.vertex_charts.row(boundary.vertices.back());
    // Both rows are ascending: walk them together for a shared chart of the edge's axis.
    for (size_t i = 0, j = 0; i < first.size() && j < last.size();) {
      if (first[i] < last[j]) {
        ++i;
      } else if (last[j] < first[i]) {
        ++j;
      } else {
        if (label_axis(analysis.chart_label[static_cast<size_t>(first[i])]) == boundary.axis) {
          result.push_back(b);
          break;
        }
        ++i, ++j;
      }
    }
  }
  return result;
}

}  // namespace polyskel::polycut
