// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/surface_map.h"

#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <fmt/format.h>

#include "polycut/detail/deformation_engine.h"
#include "polycut/detail/polycube_charts.h"
#include "polycut/detail/tet_untangling.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_adjacency.h"

namespace polyskel::polycut {

void SurfaceMapOptions::validate() const {
  if (max_untangle_sweeps < 0) throw InvalidInputError("SurfaceMapOptions.max_untangle_sweeps must be >= 0");
}

namespace {

using detail::PolycubeCharts;

Vec3 row(const Eigen::MatrixX3d& V, int v) { return V.row(v).transpose(); }

bool faces_its_label(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Labeling& labeling, int f) {
  const Vec3 n = (row(V, F(f, 1)) - row(V, F(f, 0))).cross(row(V, F(f, 2)) - row(V, F(f, 0)));
  return n.dot(label_direction(labeling(f))) > 0.0;
}

/// Places the vertices of each chart boundary (a chain between two corners) on the segment
/// between its corners at the chain's input arc-length fraction. Returns (chains, degenerate).
std::pair<int, int> map_boundaries_by_arc_length(const TriMesh& surface, const geometry::MeshAdjacency& adjacency,
                                                 const PolycubeCharts& charts, Eigen::MatrixX3d& P) {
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
  int n_chains = 0, n_degenerate = 0;
  for (const auto& [pair, graph] : chain_graph) {
    const int axis = 3 - label_axis(charts.chart_label[static_cast<size_t>(pair.first)]) -
                     label_axis(charts.chart_label[static_cast<size_t>(pair.second)]);
    std::map<int, bool> visited;
    for (const auto& [start, neighbours] : graph) {
      if (neighbours.size() != 1 || visited[start]) continue;
      std::vector<int> chain{start};
      for (int previous = -1, current = start;;) {
        const auto& next = graph.at(current);
        const auto it = std::find_if(next.begin(), next.end(), [&](int w) { return w != previous; });
        if (it == next.end()) break;
        previous = current;
        current = *it;
        chain.push_back(current);
        if (graph.at(current).size() != 2) break;  // the corner at the other end
      }
      for (int v : chain) visited[v] = true;
      std::vector<double> length(chain.size(), 0.0);
      for (size_t k = 1; k < chain.size(); ++k)
        length[k] = length[k - 1] + (surface.vertex(chain[k]) - surface.vertex(chain[k - 1])).norm();
      const double a = P(chain.front(), axis), b = P(chain.back(), axis);
      ++n_chains;
      if (std::abs(b - a) <= 1e-12 * std::max(1.0, std::abs(a))) ++n_degenerate;
      for (size_t k = 1; k + 1 < chain.size(); ++k) P(chain[k], axis) = a + (length[k] / length.back()) * (b - a);
    }
  }
  return {n_chains, n_degenerate};
}

/// Mean-value (Floater) embedding of every chart interior, boundaries fixed. Weights use the
/// geometry `W` of each face (positioned surface or input, per chart).
/// Weights per chart: 0 mean-value on the positioned surface, 1 mean-value on the input, 2 uniform
/// (Tutte's barycentric embedding).
void embed_chart_interiors(const TriMesh& surface, const PolycubeCharts& charts, const std::vector<char>& use_input,
                           const Eigen::MatrixX3d& positioned, Eigen::MatrixX3d& P) {
  const int n_vertices = surface.n_vertices();
  std::vector<int> unknown(static_cast<size_t>(n_vertices), -1);
  int n_unknown = 0;
  for (int v = 0; v < n_vertices; ++v)
    if ((charts.vertex_plane.row(v).array() >= 0).count() == 1) unknown[static_cast<size_t>(v)] = n_unknown++;
  if (n_unknown == 0) return;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(n_unknown, 3);
  for (int f = 0; f < surface.n_faces(); ++f) {
    const int mode = use_input[static_cast<size_t>(charts.chart_of_face(f))];
    const bool input = mode == 1;
    for (int k = 0; k < 3; ++k) {
      const int i = surface.F(f, k), j = surface.F(f, (k + 1) % 3), l = surface.F(f, (k + 2) % 3);
      const int ui = unknown[static_cast<size_t>(i)];
      if (ui < 0) continue;
      const Vec3 xi = input ? surface.vertex(i) : row(positioned, i);
      const Vec3 xj = input ? surface.vertex(j) : row(positioned, j);
      const Vec3 xl = input ? surface.vertex(l) : row(positioned, l);
      const double angle = std::atan2((xj - xi).cross(xl - xi).norm(), (xj - xi).dot(xl - xi));
      const double t = std::tan(0.5 * angle);
      for (const auto& [other, x] : {std::pair<int, Vec3>{j, xj}, std::pair<int, Vec3>{l, xl}}) {
        const double w = mode == 2 ? 0.5 : t / std::max((x - xi).norm(), 1e-300);  // 0.5: each edge is seen twice
        triplets.emplace_back(ui, ui, w);
        const int uo = unknown[static_cast<size_t>(other)];
        if (uo >= 0) triplets.emplace_back(ui, uo, -w);
        else rhs.row(ui) += w * P.row(other);
      }
    }
  }
  Eigen::SparseMatrix<double> A(n_unknown, n_unknown);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw SolverError("mean-value embedding of the charts: factorisation failed");
  const Eigen::MatrixXd X = lu.solve(Eigen::MatrixXd(rhs));
  if (!X.allFinite()) throw SolverError("mean-value embedding of the charts produced non-finite positions");
  for (int v = 0; v < n_vertices; ++v) {
    const int u = unknown[static_cast<size_t>(v)];
    if (u < 0) continue;
    for (int axis = 0; axis < 3; ++axis)
      if (charts.vertex_plane(v, axis) < 0) P(v, axis) = X(u, axis);  // the plane coordinate stays exact
  }
}

}  // namespace

SurfaceMapResult map_to_polycube(const TriMesh& surface, const TetMeshingResult& volume, const Labeling& labeling,
                                 const PolycubePositioningResult& positioned, const SurfaceMapOptions& options) {
  options.validate();
  detail::check_volume_inputs(surface, volume);
  if (positioned.V.rows() != volume.tets.V.rows())
    throw InvalidInputError("map_to_polycube: the positioned PolyCube is not of this tet mesh");
  const PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);
  const geometry::MeshAdjacency adjacency = geometry::build_adjacency(surface);

  SurfaceMapResult result;
  Eigen::MatrixX3d P = positioned.V.topRows(surface.n_vertices());
  // A chart folded by the positioning takes its embedding weights from the input surface.
  std::vector<char> use_input(static_cast<size_t>(charts.n_charts()), 0);
  for (int f = 0; f < surface.n_faces(); ++f)
    if (!faces_its_label(P, surface.F, labeling, f)) use_input[static_cast<size_t>(charts.chart_of_face(f))] = 1;
  std::tie(result.n_polycube_edges, result.n_degenerate_polycube_edges) =
      map_boundaries_by_arc_length(surface, adjacency, charts, P);
  {
    // Per chart, the first embedding without flipped triangles among: mean-value weights as chosen
    // above, mean-value weights of the input, uniform weights; else the one with the fewest flips.
    const Eigen::MatrixX3d boundary_fixed = P;
    std::vector<Eigen::MatrixX3d> candidates;
    std::vector<std::vector<int>> flips;
    for (int mode = 0; mode < 3; ++mode) {
      std::vector<char> modes = use_input;
      if (mode > 0) std::fill(modes.begin(), modes.end(), static_cast<char>(mode));
      Eigen::MatrixX3d candidate = boundary_fixed;
      embed_chart_interiors(surface, charts, modes, positioned.V, candidate);
      std::vector<int> chart_flips(static_cast<size_t>(charts.n_charts()), 0);
      for (int f = 0; f < surface.n_faces(); ++f)
        if (!faces_its_label(candidate, surface.F, labeling, f)) ++chart_flips[static_cast<size_t>(charts.chart_of_face(f))];
      candidates.push_back(std::move(candidate));
      flips.push_back(std::move(chart_flips));
      if (std::all_of(flips.back().begin(), flips.back().end(), [](int n) { return n == 0; }) && mode == 0) break;
    }
    std::vector<int> best(static_cast<size_t>(charts.n_charts()), 0);
    for (int c = 0; c < charts.n_charts(); ++c)
      for (size_t m = 1; m < candidates.size(); ++m)
        if (flips[m][static_cast<size_t>(c)] < flips[static_cast<size_t>(best[static_cast<size_t>(c)])][static_cast<size_t>(c)])
          best[static_cast<size_t>(c)] = static_cast<int>(m);
    // A vertex takes the candidate of its chart (chart-interior vertices belong to one chart).
    for (int f = 0; f < surface.n_faces(); ++f) {
      const auto& chosen = candidates[static_cast<size_t>(best[static_cast<size_t>(charts.chart_of_face(f))])];
      for (int k = 0; k < 3; ++k) P.row(surface.F(f, k)) = chosen.row(surface.F(f, k));
    }
  }
  for (int f = 0; f < surface.n_faces(); ++f) result.n_flipped_faces += faces_its_label(P, surface.F, labeling, f) ? 0 : 1;
  for (int v = 0; v < surface.n_vertices(); ++v)
    for (int axis = 0; axis < 3; ++axis) {
      const int plane = charts.vertex_plane(v, axis);
      if (plane >= 0)
        result.planarity_residual = std::max(
            result.planarity_residual, std::abs(P(v, axis) - positioned.planes[static_cast<size_t>(plane)].coordinate));
    }

  detail::DeformationEngine engine(surface.F, volume.tets, charts);
  result.V = engine.solve_interior(positioned.V, P);
  const detail::UntangleStats untangling =
      detail::untangle_free_vertices(volume.tets.T, surface.n_vertices(), result.V, options.max_untangle_sweeps);
  result.n_inverted_tets_before_untangling = untangling.n_inverted_before;
  result.n_inverted_tets = count_inverted_tets(result.V, volume.tets.T);
  logger().debug("surface map: {} PolyCube edges ({} degenerate), {} flipped faces, inverted tets {} -> {}",
                 result.n_polycube_edges, result.n_degenerate_polycube_edges, result.n_flipped_faces,
                 untangling.n_inverted_before, result.n_inverted_tets);
  return result;
}

}  // namespace polyskel::polycut
