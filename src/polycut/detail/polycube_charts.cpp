// SPDX-License-Identifier: GPL-3.0-or-later
#include "polycut/detail/polycube_charts.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "polyskel/core/error.h"
#include "polyskel/core/types.h"
#include "polyskel/core/union_find.h"
#include "polyskel/geometry/mesh_adjacency.h"

namespace polyskel::polycut::detail {

namespace {

/// Dense renumbering of the sets in increasing element order (the representative is the smallest
/// element of its set, so the numbering does not depend on the order of the unions).
std::vector<int> compact_roots(UnionFind& sets, int n, int* n_groups) {
  std::vector<int> id(static_cast<size_t>(n), -1), group(static_cast<size_t>(n), -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    const int root = sets.find(i);
    if (id[static_cast<size_t>(root)] < 0) id[static_cast<size_t>(root)] = next++;
    group[static_cast<size_t>(i)] = id[static_cast<size_t>(root)];
  }
  *n_groups = next;
  return group;
}

}  // namespace

PolycubeCharts analyse_polycube_charts(const Eigen::MatrixX3i& F, int n_vertices, const Labeling& labeling) {
  const int n_faces = static_cast<int>(F.rows());
  if (labeling.size() != n_faces)
    throw InvalidInputError(fmt::format("labelling has {} labels for {} triangles", labeling.size(), n_faces));
  for (int f = 0; f < n_faces; ++f)
    if (labeling(f) < 0 || labeling(f) >= kNumLabels)
      throw InvalidInputError(fmt::format("label {} of triangle {} is outside [0, 6)", labeling(f), f));
  TriMesh connectivity;
  connectivity.V = Eigen::MatrixX3d::Zero(n_vertices, 3);
  connectivity.F = F;
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(connectivity);

  PolycubeCharts charts;
  UnionFind face_sets(n_faces);
  for (int f = 0; f < n_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const int g = adjacency.face_faces(f, k);
      if (g >= 0 && labeling(g) == labeling(f)) face_sets.unite(f, g);
    }
  int n_charts = 0;
  const std::vector<int> chart = compact_roots(face_sets, n_faces, &n_charts);
  charts.chart_of_face = Eigen::Map<const Eigen::VectorXi>(chart.data(), n_faces);
  charts.chart_label.assign(static_cast<size_t>(n_charts), -1);
  for (int f = 0; f < n_faces; ++f) charts.chart_label[static_cast<size_t>(chart[static_cast<size_t>(f)])] = labeling(f);

  // Charts of the same axis meeting at a vertex must lie on one plane.
  UnionFind chart_sets(n_charts);
  charts.interior_label = Eigen::VectorXi::Constant(n_vertices, -1);
  for (int v = 0; v < n_vertices; ++v) {
    const auto faces = adjacency.vertex_faces.row(v);
    if (faces.empty()) continue;
    std::array<int, 3> first_chart_of_axis{-1, -1, -1};
    bool single_label = true;
    for (int f : faces) {
      const int label = labeling(f);
      if (label != labeling(faces[0])) single_label = false;
      int& first = first_chart_of_axis[static_cast<size_t>(label_axis(label))];
      const int c = chart[static_cast<size_t>(f)];
      if (first < 0) first = c; else chart_sets.unite(first, c);
    }
    for (int f : faces)
      for (int g : faces)
        if (are_opposite(labeling(f), labeling(g)))
          throw InvalidInputError(fmt::format("labelling puts opposite labels {} and {} on vertex {}",
                                              label_name(labeling(f)), label_name(labeling(g)), v));
    if (single_label) charts.interior_label(v) = labeling(faces[0]);
  }
  int n_planes = 0;
  charts.plane_of_chart = compact_roots(chart_sets, n_charts, &n_planes);
  charts.plane_axis.assign(static_cast<size_t>(n_planes), -1);
  for (int c = 0; c < n_charts; ++c)
    charts.plane_axis[static_cast<size_t>(charts.plane_of_chart[static_cast<size_t>(c)])] =
        label_axis(charts.chart_label[static_cast<size_t>(c)]);
  charts.vertex_plane = Eigen::MatrixX3i::Constant(n_vertices, 3, -1);
  for (int f = 0; f < n_faces; ++f) {
    const int plane = charts.plane_of_chart[static_cast<size_t>(chart[static_cast<size_t>(f)])];
    for (int k = 0; k < 3; ++k) charts.vertex_plane(F(f, k), label_axis(labeling(f))) = plane;
  }
  return charts;
}

std::array<int, 2> chart_plane_axes(int label) {
  const int axis = label_axis(label);
  const bool positive = label_direction(label)(axis) > 0.0;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  return positive ? std::array<int, 2>{u, v} : std::array<int, 2>{v, u};
}

std::vector<PolycubeChain> polycube_chains(const Eigen::MatrixX3i& F, int n_vertices, const PolycubeCharts& charts) {
  TriMesh mesh;
  mesh.F = F;
  mesh.V = Eigen::MatrixX3d::Zero(n_vertices, 3);
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(mesh);
  std::map<std::pair<int, int>, std::map<int, std::vector<int>>> chain_graph;  // chart pair -> vertex -> neighbours
  for (int e = 0; e < adjacency.n_edges(); ++e) {
    const auto faces = adjacency.edge_faces.row(e);
    if (faces.size() != 2) continue;
    const int c1 = charts.chart_of_face(faces[0]), c2 = charts.chart_of_face(faces[1]);
    if (c1 == c2) continue;
    auto& graph = chain_graph[std::minmax(c1, c2)];
    graph[adjacency.edges(e, 0)].push_back(adjacency.edges(e, 1));
    graph[adjacency.edges(e, 1)].push_back(adjacency.edges(e, 0));
  }
  std::vector<PolycubeChain> chains;
  for (const auto& [pair, graph] : chain_graph) {
    std::map<int, bool> visited;
    for (const auto& [start, neighbours] : graph) {
      if (neighbours.size() != 1 || visited[start]) continue;
      PolycubeChain chain{{pair.first, pair.second}, {start}};
      for (int previous = -1, current = start;;) {
        const auto& next = graph.at(current);
        const auto it = std::find_if(next.begin(), next.end(), [&](int w) { return w != previous; });
        if (it == next.end()) break;
        previous = current;
        current = *it;
        chain.vertices.push_back(current);
        if (graph.at(current).size() != 2) break;  // the corner at the other end
      }
      for (int v : chain.vertices) visited[v] = true;
      chains.push_back(std::move(chain));
    }
  }
  return chains;
}

}  // namespace polyskel::polycut::detail
