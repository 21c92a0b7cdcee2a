// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_positioning.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "polycut/detail/deformation_engine.h"
#include "polycut/detail/polycube_charts.h"
#include "polycut/detail/tet_untangling.h"
#include "polyskel/polycut/polycube_edge_orientation.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"

namespace polyskel::polycut {

void PolycubePositioningOptions::validate() const {
  deformation.validate();
  if (n_soft_iterations < 0) throw InvalidInputError("PolycubePositioningOptions.n_soft_iterations must be >= 0");
  if (!(soft_planarity_weight > 0.0) || !std::isfinite(soft_planarity_weight))
    throw InvalidInputError("PolycubePositioningOptions.soft_planarity_weight must be > 0");
  if (n_hard_iterations < 1) throw InvalidInputError("PolycubePositioningOptions.n_hard_iterations must be >= 1");
  if (max_untangle_sweeps < 0) throw InvalidInputError("PolycubePositioningOptions.max_untangle_sweeps must be >= 0");
}

namespace {

int count_flipped_faces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Labeling& labeling) {
  int n = 0;
  for (int f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)).transpose();
    const Vec3 normal = (Vec3(V.row(F(f, 1)).transpose()) - a).cross(Vec3(V.row(F(f, 2)).transpose()) - a);
    n += normal.dot(label_direction(labeling(f))) <= 0.0 ? 1 : 0;
  }
  return n;
}

double planarity_residual(const Eigen::MatrixX3d& V, const detail::PolycubeCharts& charts,
                          const std::vector<PolycubePlane>& planes) {
  double residual = 0.0;
  for (int v = 0; v < charts.vertex_plane.rows(); ++v)
    for (int axis = 0; axis < 3; ++axis) {
      const int p = charts.vertex_plane(v, axis);
      if (p >= 0) residual = std::max(residual, std::abs(V(v, axis) - planes[static_cast<size_t>(p)].coordinate));
    }
  return residual;
}

/// Order of the two corner planes of a chain (the PolyCube edge's end planes): sign * (z[last] -
/// z[first]) >= gap keeps the PolyCube face on the side of the edge where its chart lies.
struct PlaneOrder {
  int first = 0, last = 0;
  double sign = 1.0, gap = 0.0;
};

/// The order each PolyCube edge needs, read on the (soft-planar) positions U: walking a chart's
/// boundary with the chart on the left (its triangles are counter-clockwise seen along the
/// label), the side of the edge where the chart's triangles lie fixes the walking direction
/// along the edge's axis. +1 / -1 as PolycubeEdgeOrientation::sign; 0 where the two charts
/// disagree (U folded there) or the edge has zero length.
std::vector<int> edge_signs_read_on(const TriMesh& surface, const detail::PolycubeCharts& charts,
                                    const std::vector<PolycubeEdge>& edges, const Eigen::MatrixX3d& U) {
  std::unordered_map<long long, int> face_of_half_edge;
  const long long n = surface.n_vertices();
  for (int f = 0; f < surface.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) face_of_half_edge[surface.F(f, k) * n + surface.F(f, (k + 1) % 3)] = f;
  std::vector<int> signs;
  for (const PolycubeEdge& edge : edges) {
    const std::vector<int>& path = edge.vertices;
    const std::array<int, 2> axes{label_axis(charts.chart_label[static_cast<size_t>(edge.charts[0])]),
                                  label_axis(charts.chart_label[static_cast<size_t>(edge.charts[1])])};
    const int axis = edge.axis;
    if (edge.first_plane < 0 || edge.last_plane < 0 || edge.first_plane == edge.last_plane) {
      signs.push_back(0);
      continue;
    }
    std::array<double, 2> sign{};
    for (int side = 0; side < 2; ++side) {
      const int chart = edge.charts[static_cast<size_t>(side)];
      const int across = axes[static_cast<size_t>(1 - side)];  // the edge lies on a plane of this axis
      const std::array<int, 2> uv = detail::chart_plane_axes(charts.chart_label[static_cast<size_t>(chart)]);
      const double frame = uv[0] == axis ? 1.0 : -1.0;  // (u, v) = (edge axis, across) or (across, edge axis)
      double sum = 0.0;
      for (size_t k = 0; k + 1 < path.size(); ++k) {
        for (const auto& [i, j, forward] : {std::tuple{path[k], path[k + 1], 1.0}, std::tuple{path[k + 1], path[k], -1.0}}) {
          const auto it = face_of_half_edge.find(i * n + j);
          if (it == face_of_half_edge.end() || charts.chart_of_face(it->second) != chart) continue;
          int w = surface.F(it->second, 0);
          for (int c = 0; c < 3; ++c)
            if (surface.F(it->second, c) != i && surface.F(it->second, c) != j) w = surface.F(it->second, c);
          sum += forward * frame * (U(w, across) - 0.5 * (U(i, across) + U(j, across)));
        }
      }
      sign[static_cast<size_t>(side)] = sum > 0.0 ? 1.0 : (sum < 0.0 ? -1.0 : 0.0);
    }
    signs.push_back(sign[0] != 0.0 && sign[0] == sign[1] ? static_cast<int>(sign[0]) : 0);
  }
  return signs;
}

/// The plane orders of the oriented edges, each at least a quarter of the edge's length (on U).
std::vector<PlaneOrder> plane_orders(const std::vector<PolycubeEdge>& edges, const std::vector<int>& sign,
                                     const Eigen::MatrixX3d& U) {
  std::vector<PlaneOrder> orders;
  for (size_t e = 0; e < edges.size(); ++e) {
    if (sign[e] == 0) continue;
    const std::vector<int>& path = edges[e].vertices;
    double length = 0.0;
    for (size_t k = 0; k + 1 < path.size(); ++k) length += (U.row(path[k + 1]) - U.row(path[k])).norm();
    orders.push_back({edges[e].first_plane, edges[e].last_plane, static_cast<double>(sign[e]), 0.25 * length});
  }
  return orders;
}

/// Moves the plane coordinates as little as possible (cyclic projections onto each violated
/// order, both planes moving half-way) until every order holds. Returns the orders violated first.
int enforce_plane_orders(const std::vector<PlaneOrder>& orders, Eigen::VectorXd& z) {
  int n_violated = 0;
  for (const PlaneOrder& o : orders) n_violated += o.sign * (z(o.last) - z(o.first)) < o.gap ? 1 : 0;
  for (int sweep = 0; sweep < 1000; ++sweep) {
    bool changed = false;
    for (const PlaneOrder& o : orders) {
      const double violation = o.gap - o.sign * (z(o.last) - z(o.first));
      if (violation <= 1e-12 * std::max(1.0, o.gap)) continue;
      z(o.last) += 0.5 * o.sign * violation;
      z(o.first) -= 0.5 * o.sign * violation;
      changed = true;
    }
    if (!changed) break;
  }
  return n_violated;
}

}  // namespace

PolycubePositioningResult position_polycube(const TriMesh& surface, const TetMeshingResult& volume,
                                            const Labeling& labeling, const PolycubePositioningOptions& options,
                                            const ProgressCallback& progress) {
  options.validate();
  detail::check_volume_inputs(surface, volume);
  const detail::PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);
  detail::DeformationEngine engine(surface.F, volume.tets, charts);
  const int n_steps = options.deformation.n_iterations + options.n_soft_iterations + options.n_hard_iterations;
  int step = 0;
  auto advance = [&] { report_progress(progress, "polycube positioning", ++step / static_cast<double>(n_steps)); };

  PolycubePositioningResult result;
  Eigen::MatrixX3d U = volume.tets.V;
  result.normal_deviation_input_deg = detail::normal_deviation(U, surface.F, labeling).mean_deg;
  for (int i = 0; i < options.deformation.n_iterations; ++i, advance()) U = engine.solve_free(U, engine.rotations(U));
  result.normal_deviation_deformed_deg = detail::normal_deviation(U, surface.F, labeling).mean_deg;
  for (int i = 0; i < options.n_soft_iterations; ++i, advance())
    U = engine.solve_soft_planar(U, engine.rotations(U), options.soft_planarity_weight);
  result.normal_deviation_soft_deg = detail::normal_deviation(U, surface.F, labeling).mean_deg;
  const Eigen::MatrixX3d soft = U;
  Eigen::VectorXd plane_coordinates;
  for (int i = 0; i < options.n_hard_iterations; ++i, advance())
    U = engine.solve_hard_planar(U, engine.rotations(U), &plane_coordinates);
  if (options.enforce_plane_order) {
    // The hard solve does not order the planes: a small face can come out mirrored (its two
    // bounding planes swapped), which no embedding of its chart can repair.
    const std::vector<PolycubeEdge> edges = polycube_edges(surface, labeling);
    for (const PolycubeEdge& e : edges)
      if (e.first_plane >= 0 && e.first_plane == e.last_plane)
        logger().warn("the PolyCube edge between charts {} and {} starts and ends on one plane (both corners touch "
                      "charts of plane {}): it has zero length, no embedding of its faces exists",
                      e.charts[0], e.charts[1], e.first_plane);
    const PolycubeEdgeOrientation orientation = orient_polycube_edges(
        surface, labeling, edges, edge_signs_read_on(surface, charts, edges, soft), plane_coordinates);
    result.n_faces_misturned = orientation.n_bad_faces_before;
    result.n_faces_misturned_after = orientation.n_bad_faces;
    result.n_corners_misturned_after = orientation.n_bad_corners;
    result.n_plane_pairs_reoriented = orientation.n_pairs_flipped;
    result.labeling_unrealisable = orientation.proven_unrealisable;
    if (orientation.proven_unrealisable)
      logger().warn("the labelling is valid, but no PolyCube realises it: no order of its planes lets {} of its faces "
                    "turn as embedded faces; the map will keep flipped triangles",
                    orientation.n_bad_faces + orientation.n_bad_corners);
    logger().debug("positioning: edge orientation: {} faces with a wrong turning number ({} corners with two reflex "
                   "angles), {} plane pairs reversed, {} faces / {} corners left",
                   orientation.n_bad_faces_before, orientation.n_bad_corners_before, orientation.n_pairs_flipped,
                   orientation.n_bad_faces, orientation.n_bad_corners);
    result.n_plane_orders_violated = enforce_plane_orders(plane_orders(edges, orientation.sign, soft), plane_coordinates);
    for (int v = 0; v < surface.n_vertices(); ++v)
      for (int axis = 0; axis < 3; ++axis)
        if (charts.vertex_plane(v, axis) >= 0) U(v, axis) = plane_coordinates(charts.vertex_plane(v, axis));
  }

  result.V = std::move(U);
  result.chart_of_face = charts.chart_of_face;
  result.chart_label = charts.chart_label;
  result.plane_of_chart = charts.plane_of_chart;
  result.planes.resize(static_cast<size_t>(charts.n_planes()));
  for (int p = 0; p < charts.n_planes(); ++p)
    result.planes[static_cast<size_t>(p)] = {charts.plane_axis[static_cast<size_t>(p)], plane_coordinates(p)};
  result.planarity_residual = planarity_residual(result.V, charts, result.planes);
  result.n_flipped_faces = count_flipped_faces(result.V, surface.F, labeling);
  // With flipped surface triangles the tets resting on them cannot be untangled by interior moves,
  // and the surface map re-solves the whole interior anyway: untangle only a clean surface.
  const detail::UntangleStats untangling =
      result.n_flipped_faces == 0
          ? detail::untangle_free_vertices(volume.tets.T, volume.n_surface_vertices, result.V, options.max_untangle_sweeps)
          : detail::UntangleStats{count_inverted_tets(result.V, volume.tets.T), 0, 0};
  result.n_inverted_tets_before_untangling = untangling.n_inverted_before;
  result.n_inverted_tets = count_inverted_tets(result.V, volume.tets.T);
  logger().debug("positioning: normal deviation {:.2f} -> {:.2f} -> {:.2f} deg, inverted tets {} -> {} "
                 "({} untangling sweeps), {} flipped faces, {} plane orders enforced",
                 result.normal_deviation_input_deg, result.normal_deviation_deformed_deg,
                 result.normal_deviation_soft_deg, untangling.n_inverted_before, result.n_inverted_tets,
                 untangling.n_sweeps, result.n_flipped_faces, result.n_plane_orders_violated);
  return result;
}

}  // namespace polyskel::polycut
