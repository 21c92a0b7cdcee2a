// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycube_volume.h"

#include <vector>

#include "polycut/detail/self_intersection.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/polycube_deformation.h"
#include "polyskel/polycut/surface_refinement.h"

namespace polyskel::polycut {

void PolycubeVolumeOptions::validate() const {
  small_charts.validate();
  surface_refinement.validate();
  tet_meshing.validate();
  boundary_refinement.validate();
  positioning.validate();
  surface_map.validate();
  quantization.validate();
  hex_meshing.validate();
  hex_smoothing.validate();
}

namespace {

/// §2.4.3: the tentative PolyCube of Eq. 2.4, then the boundary refinement of Eq. 2.5 on it.
/// A refined labelling with chart chords has them split (and the volume meshed again); if the
/// split surface would self-intersect, the refinement is dropped.
void refine_labeling_on_tentative_polycube(PolycubeVolumeResult& result, TetMeshingResult& volume,
                                           const PolycubeVolumeOptions& options) {
  const PolycubeDeformationResult tentative =
      deform_towards_polycube(result.surface, volume, result.labeling, options.positioning.deformation);
  Labeling refined = result.labeling;
  result.boundary_refinement = refine_boundaries(
      result.surface, tentative.V.topRows(result.surface.n_vertices()), refined, options.boundary_refinement);
  if (result.boundary_refinement.faces_relabelled == 0) return;
  TriMesh split = result.surface;
  const int chords = split_chart_chords(split, refined);
  if (chords > 0 && detail::find_self_intersection(split)) {
    logger().warn("boundary refinement dropped: splitting its {} chart chords would make the surface self-intersect",
                  chords);
    result.boundary_refinement.dropped = true;
    return;
  }
  result.labeling = std::move(refined);
  if (chords == 0) return;
  result.surface = std::move(split);
  result.n_split_chords += chords;
  volume = tetrahedralize_interior(result.surface, options.tet_meshing);
}

/// Long edges (surface_refinement.h), then chart chords (split_chart_chords) of result.surface,
/// which holds the input with its absorbed labelling. Midpoints between nearly coplanar slivers
/// can make the surface self-intersect by round-off: then the chords alone are tried, then none.
void split_surface_for_volume(PolycubeVolumeResult& result, const TriMesh& input_surface,
                              const PolycubeVolumeOptions& options) {
  const TriMesh unsplit_surface = result.surface;
  const Labeling unsplit_labeling = result.labeling;
  result.surface_refinement =
      refine_surface_for_hex_size(result.surface, result.labeling, options.quantization, options.surface_refinement);
  result.n_split_chords = split_chart_chords(result.surface, result.labeling);
  const auto intersects_by_round_off = [&] {
    return detail::find_self_intersection(result.surface) && !detail::find_self_intersection(input_surface);
  };
  if (result.surface_refinement.n_split_edges > 0 && intersects_by_round_off()) {
    logger().warn("splitting {} long edges made the surface self-intersect by round-off: they are kept",
                  result.surface_refinement.n_split_edges);
    result.surface = unsplit_surface;
    result.labeling = unsplit_labeling;
    result.surface_refinement = {};
    result.n_split_chords = split_chart_chords(result.surface, result.labeling);
  }
  if (result.n_split_chords > 0 && result.surface_refinement.n_split_edges == 0 && intersects_by_round_off()) {
    logger().warn("chord splitting made the surface self-intersect by round-off: {} chords kept", result.n_split_chords);
    result.surface = unsplit_surface;
    result.labeling = unsplit_labeling;
    result.n_split_chords = 0;
  }
}

}  // namespace

namespace {

/// Hex mesh, smoothing and metrics of result.quantized with the grid points located as `meshing` says.
void mesh_smooth_and_measure(PolycubeVolumeResult& result, const PolycubeVolumeOptions& options,
                             const HexMeshingOptions& meshing) {
  Timer timer;
  result.hex = build_hex_mesh(result.tets, result.polycube_tets.V, result.quantized, result.surface.n_vertices(), meshing);
  result.times.emplace_back("hex meshing", timer.seconds());
  timer.reset();
  const HexBoundarySupport support{result.surface, result.labeling, result.chart_of_face, result.hex.grid_V};
  result.hex_smoothing = smooth_hex_mesh(result.hex.hexes, result.hex.boundary_quads, support, options.hex_smoothing);
  result.times.emplace_back("hex smoothing", timer.seconds());
  timer.reset();
  result.hex_scaled_jacobian = hex_scaled_jacobians(result.hex.hexes);
  result.hex_quality = scaled_jacobian_stats(result.hex_scaled_jacobian);
  result.hausdorff = hausdorff_distance(result.surface, result.hex.hexes.V, result.hex.boundary_quads);
  result.hausdorff_rel = result.input_diagonal > 0.0 ? result.hausdorff.symmetric() / result.input_diagonal : 0.0;
  result.times.emplace_back("hex metrics", timer.seconds());
}

}  // namespace

void build_polycube_hex_mesh(PolycubeVolumeResult& result, const PolycubeVolumeOptions& options,
                             const ProgressCallback& progress) {
  Timer timer;
  report_progress(progress, "quantisation", 0.0);
  result.quantized = quantize_polycube(result.polycube_tets, result.surface.F, result.labeling, result.planes, options.quantization);
  result.times.emplace_back("quantisation", timer.seconds());
  report_progress(progress, "hex meshing", 0.0);
  mesh_smooth_and_measure(result, options, options.hex_meshing);
  const bool folded = result.quantized.n_inverted_tets > 0 || result.quantized.n_flipped_faces > 0;
  if (options.hex_meshing.retry_where_folded && result.hex_quality.n_inverted > 0 && folded &&
      options.hex_meshing.location == HexMeshingOptions::Location::quantised_tets) {
    // Inverted hexes where the quantised tets fold: locate again through the exact inverse there,
    // and keep whichever mesh has fewer inverted hexes (then the higher minimum).
    PolycubeVolumeResult retry = result;
    HexMeshingOptions meshing = options.hex_meshing;
    meshing.location = HexMeshingOptions::Location::exact_inverse_where_folded;
    mesh_smooth_and_measure(retry, options, meshing);
    logger().debug("hex meshing: {} inverted hexes (SJ min {:.4g}) with the straight quantised tets, {} ({:.4g}) with the "
                   "exact inverse where they fold",
                   result.hex_quality.n_inverted, result.hex_quality.min, retry.hex_quality.n_inverted, retry.hex_quality.min);
    const bool better = retry.hex_quality.n_inverted < result.hex_quality.n_inverted ||
                        (retry.hex_quality.n_inverted == result.hex_quality.n_inverted &&
                         retry.hex_quality.min > result.hex_quality.min);
    if (better) {
      retry.hex_located_where_folded = true;
      result = std::move(retry);
    } else {
      result.times = std::move(retry.times);  // both attempts' times
    }
  }
  result.has_hex = true;
  report_progress(progress, "hex meshing", 1.0);
}

PolycubeVolumeResult run_polycube_volume(const TriMesh& input_surface, const Labeling& input_labeling,
                                         const PolycubeVolumeOptions& options, const ProgressCallback& progress) {
  options.validate();
  PolycubeVolumeResult result;
  Timer timer;
  report_progress(progress, "tet meshing", 0.0);
  result.surface = input_surface;
  Labeling absorbed_labeling = input_labeling;
  result.small_charts = absorb_small_charts(input_surface, absorbed_labeling, options.small_charts);
  result.labeling = absorbed_labeling;
  split_surface_for_volume(result, input_surface, options);
  TetMeshingResult volume = tetrahedralize_interior(result.surface, options.tet_meshing);
  result.times.emplace_back("tet meshing", timer.seconds());
  if (options.boundary_refinement.enabled) {
    timer.reset();
    report_progress(progress, "boundary refinement", 0.0);
    refine_labeling_on_tentative_polycube(result, volume, options);
    result.times.emplace_back("boundary refinement", timer.seconds());
  }
  const TriMesh& surface = result.surface;
  const Labeling& labeling = result.labeling;

  timer.reset();
  const PolycubePositioningResult positioned = position_polycube(surface, volume, labeling, options.positioning, progress);
  result.times.emplace_back("positioning", timer.seconds());

  timer.reset();
  report_progress(progress, "surface map", 0.0);
  const SurfaceMapResult map = map_to_polycube(surface, volume, labeling, positioned, options.surface_map);
  result.times.emplace_back("surface map", timer.seconds());
  report_progress(progress, "surface map", 1.0);

  result.tets = volume.tets;
  result.polycube_tets.T = volume.tets.T;
  result.polycube_tets.V = map.V;
  result.polycube.F = surface.F;
  result.polycube.V = map.V.topRows(surface.n_vertices());
  result.chart_of_face = positioned.chart_of_face;
  result.planes = positioned.planes;
  result.n_charts = static_cast<int>(positioned.chart_label.size());
  // Corners: vertices whose faces carry labels of all three axes.
  std::vector<int> axes_at_vertex(static_cast<size_t>(surface.n_vertices()), 0);
  for (int f = 0; f < surface.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) axes_at_vertex[static_cast<size_t>(surface.F(f, k))] |= 1 << label_axis(labeling(f));
  for (int mask : axes_at_vertex) result.n_corners += mask == 7 ? 1 : 0;
  result.n_polycube_edges = map.n_polycube_edges;
  result.n_degenerate_polycube_edges = map.n_degenerate_polycube_edges;
  result.n_faces_misturned = positioned.n_faces_misturned;
  result.n_faces_misturned_after = positioned.n_faces_misturned_after + positioned.n_corners_misturned_after;
  result.n_plane_pairs_reoriented = positioned.n_plane_pairs_reoriented;
  result.labeling_unrealisable = positioned.labeling_unrealisable;
  const double diagonal = geometry::bounding_box(surface.V).diagonal();
  result.input_diagonal = diagonal;
  result.planarity_residual_rel = diagonal > 0.0 ? map.planarity_residual / diagonal : 0.0;
  result.n_inverted_tets = map.n_inverted_tets;
  result.n_flipped_faces = map.n_flipped_faces;
  result.n_flipped_faces_initial = map.n_flipped_faces_initial;
  result.normal_deviation_input_deg = positioned.normal_deviation_input_deg;
  result.normal_deviation_deformed_deg = positioned.normal_deviation_deformed_deg;
  result.normal_deviation_soft_deg = positioned.normal_deviation_soft_deg;
  result.distortion = map_distortion(surface, result.polycube.V);
  if (options.build_hex_mesh) build_polycube_hex_mesh(result, options, progress);
  return result;
}

}  // namespace polyskel::polycut
