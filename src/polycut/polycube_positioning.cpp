// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_positioning.h"

#include <algorithm>
#include <cmath>

#include "polycut/detail/deformation_engine.h"
#include "polycut/detail/polycube_charts.h"
#include "polycut/detail/tet_untangling.h"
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
  Eigen::VectorXd plane_coordinates;
  for (int i = 0; i < options.n_hard_iterations; ++i, advance())
    U = engine.solve_hard_planar(U, engine.rotations(U), &plane_coordinates);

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
                 "({} untangling sweeps), {} flipped faces",
                 result.normal_deviation_input_deg, result.normal_deviation_deformed_deg,
                 result.normal_deviation_soft_deg, untangling.n_inverted_before, result.n_inverted_tets,
                 untangling.n_sweeps, result.n_flipped_faces);
  return result;
}

}  // namespace polyskel::polycut
