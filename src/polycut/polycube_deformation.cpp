// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_deformation.h"

#include <fmt/format.h>

#include "polycut/detail/deformation_engine.h"
#include "polycut/detail/polycube_charts.h"
#include "polyskel/core/error.h"

namespace polyskel::polycut {

void PolycubeDeformationOptions::validate() const {
  if (n_iterations < 1) throw InvalidInputError("PolycubeDeformationOptions.n_iterations must be >= 1");
}

PolycubeDeformationResult deform_towards_polycube(const TriMesh& surface, const TetMeshingResult& volume,
                                                  const Labeling& labeling,
                                                  const PolycubeDeformationOptions& options,
                                                  const ProgressCallback& progress) {
  options.validate();
  detail::check_volume_inputs(surface, volume);
  const detail::PolycubeCharts charts = detail::analyse_polycube_charts(surface.F, surface.n_vertices(), labeling);
  detail::DeformationEngine engine(surface.F, volume.tets, charts);
  PolycubeDeformationResult result;
  result.V = volume.tets.V;
  result.normal_deviation_before_deg = detail::normal_deviation(result.V, surface.F, labeling).mean_deg;
  for (int iteration = 0; iteration < options.n_iterations; ++iteration) {
    result.V = engine.solve_free(result.V, engine.rotations(result.V));
    report_progress(progress, "polycube deformation", (iteration + 1.0) / options.n_iterations);
  }
  result.normal_deviation_after_deg = detail::normal_deviation(result.V, surface.F, labeling).mean_deg;
  result.n_inverted_tets = count_inverted_tets(result.V, volume.tets.T);
  return result;
}

}  // namespace polyskel::polycut
