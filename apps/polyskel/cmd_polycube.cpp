// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel polycube MESH -o DIR [--stage labeling|polycube|hex]: PolyCut (thesis ch. 2).

#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "command.h"
#include "picture_inputs.h"
#include "polyskel/core/atomic_file.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/io/labels_io.h"
#include "polyskel/io/volume_io.h"
#include "polyskel/io/write_mesh.h"
#include "polyskel/polycut/polycube_volume.h"
#include "polyskel/polycut/polycut_labeling.h"

namespace polyskel::cli {

namespace fs = std::filesystem;

nlohmann::json labeling_summary_json(const polycut::LabelingSummary& s);

namespace {

struct PolycubeArguments {
  std::string input;
  std::string output_dir;
  std::string stage = "hex";  // issue 3: the whole pipeline by default
  std::string labeling_file;
  std::string strategy = "auto";
  bool as_json = false;
  bool png = false;  // --png / --glb: pictures next to the outputs (issue 7)
  bool glb = false;
  int compactness_retries = -1;  // -1: every factor of the options' list
  int coarser_retries = -1;      // -1: every factor of the options' list
  polycut::PolycubeLabelingOptions options;
  polycut::PolycubeVolumeOptions volume;
};

io::FaceColors label_colors(const polycut::Labeling& labels) {
  io::FaceColors colors(labels.size(), 3);
  for (Eigen::Index f = 0; f < labels.size(); ++f) {
    const auto c = polycut::label_color(labels(f));
    colors.row(f) << c[0], c[1], c[2];
  }
  return colors;
}

nlohmann::json times_json(const StageTimes& times) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [stage, seconds] : times) json[stage] = json.value(stage, 0.0) + seconds;
  return json;
}

nlohmann::json parameters_json(const PolycubeArguments& a) {
  const auto& o = a.options;
  return {{"compactness", o.graph_cut.compactness},
          {"fidelity_sigma", o.graph_cut.fidelity_sigma},
          {"compactness_sigma", o.graph_cut.compactness_sigma},
          {"area_weighted", o.graph_cut.area_weighted},
          {"turning_points_unary_sigma", o.hill_climbing.turning_points.unary_sigma},
          {"small_chart_max_faces", o.small_charts.max_faces},
          {"small_chart_max_area_fraction", o.small_charts.max_area_fraction},
          {"small_chart_max_feature_angle_deg", o.small_charts.max_feature_angle_deg},
          {"small_chart_min_feature_crease_deg", o.small_charts.min_feature_crease_deg},
          {"polish_radius_in_edges", o.polish_radius_in_edges},
          {"turning_points_binary_sigma", o.hill_climbing.turning_points.binary_sigma},
          {"turning_points_coarse_fraction", o.hill_climbing.turning_points.coarse_fraction},
          {"bias_delta", o.hill_climbing.bias_delta},
          {"bias_radius_rel", o.hill_climbing.bias_radius_rel},
          {"strategy", a.strategy},
          {"max_iterations", o.hill_climbing.max_iterations},
          {"max_seconds", o.hill_climbing.max_seconds},
          {"full_thaw_every_stalls", o.hill_climbing.full_thaw_every_stalls},
          {"remove_zero_length_edges", o.remove_zero_length_edges},
          {"remove_unrealisable_faces", o.remove_unrealisable_faces},
          {"refine_when_needed", o.refine_when_needed},
          {"compactness_retry_factors", o.compactness_retry_factors},
          {"coarser_retry_factors", o.coarser_retry_factors}};
}

nlohmann::json boundary_refinement_json(const polycut::BoundaryRefinementResult& r, bool enabled) {
  return {{"enabled", enabled},
          {"pair_moves_kept", r.pair_moves_kept},
          {"corner_moves_kept", r.corner_moves_kept},
          {"moves_rolled_back", r.moves_rolled_back},
          {"faces_relabelled", r.faces_relabelled},
          {"misalignment_before_deg", r.misalignment_before_deg},
          {"misalignment_after_deg", r.misalignment_after_deg},
          {"dropped", r.dropped}};
}

int run_polycube(PolycubeArguments& a) {
  static const std::map<std::string, polycut::HillClimbingStrategy> kStrategies = {
      {"fast", polycut::HillClimbingStrategy::Fast},
      {"restart", polycut::HillClimbingStrategy::Restart},
      {"auto", polycut::HillClimbingStrategy::Auto}};
  a.options.hill_climbing.strategy = kStrategies.at(a.strategy);
  auto& retries = a.options.compactness_retry_factors;
  if (a.compactness_retries >= 0 && a.compactness_retries < static_cast<int>(retries.size()))
    retries.resize(a.compactness_retries);
  auto& coarser = a.options.coarser_retry_factors;
  if (a.coarser_retries >= 0 && a.coarser_retries < static_cast<int>(coarser.size())) coarser.resize(a.coarser_retries);
  const TriMesh mesh = read_input_mesh(a.input);
  Timer total;
  polycut::PolycubeLabelingResult result;
  if (a.labeling_file.empty()) {
    result = polycut::compute_polycube_labeling(mesh, a.options, progress_callback());
  } else {
    const auto labels = io::read_labels(a.labeling_file, mesh.n_faces());
    result = polycut::refine_polycube_labeling(mesh, labels, a.options, progress_callback());
  }

  nlohmann::json report;
  report["input"] = a.input;
  report["triangles_input"] = mesh.n_faces();
  report["triangles"] = result.surface.n_faces();
  report["refinements"] = result.n_refinements;
  report["surface"] = result.n_refinements > 0 ? "surface.obj" : a.input;
  report["flipped_orientation"] = result.flipped_orientation;
  report["status"] = result.status;
  report["converged"] = result.converged;
  report["initial"] = labeling_summary_json(result.initial);
  report["final"] = labeling_summary_json(result.final);
  report["hill_climbing"] = {{"iterations", result.hill_climbing.iterations},
                             {"frozen_charts", result.hill_climbing.n_frozen_charts},
                             {"restarts", result.hill_climbing.n_restarts},
                             {"used_restart_strategy", result.hill_climbing.used_restart},
                             {"defects_straightened", result.hill_climbing.n_straightened},
                             {"backward_charts_flipped", result.hill_climbing.n_flipped_charts},
                             {"realisability_search", result.realisability_search},
                             {"stop_reason", result.hill_climbing.stop_reason}};
  report["compactness_used"] = result.compactness_used;
  report["compactness_tried"] = result.compactness_tried;
  report["small_charts_removed"] = result.n_small_charts_removed;
  report["boundaries_polished"] = result.n_boundaries_polished;
  report["validity_repair"] = {{"rounds", result.repair.rounds},
                               {"corners_split", result.repair.corners_split},
                               {"charts_merged", result.repair.charts_merged}};
  report["parameters"] = parameters_json(a);
  StageTimes times = result.stage_seconds;

  std::optional<polycut::PolycubeVolumeResult> volume;
  if (a.stage != "labeling" && result.converged) {
    a.volume.build_hex_mesh = a.stage == "hex";
    a.volume.boundary_refinement.compactness = result.compactness_used;
    a.volume.boundary_refinement.fidelity_sigma = a.options.graph_cut.fidelity_sigma;
    a.volume.boundary_refinement.turning_points = a.options.hill_climbing.turning_points;
    volume = polycut::run_polycube_volume(result.surface, result.labels, a.volume, progress_callback());
    times.insert(times.end(), volume->times.begin(), volume->times.end());
    report["polycube"] = {{"charts", volume->n_charts},
                          {"corners", volume->n_corners},
                          {"edges", volume->n_polycube_edges},
                          {"degenerate_edges", volume->n_degenerate_polycube_edges},
                          {"misturned_faces", volume->n_faces_misturned},
                          {"misturned_faces_after_repair", volume->n_faces_misturned_after},
                          {"reoriented_plane_pairs", volume->n_plane_pairs_reoriented},
                          {"labeling_unrealisable", volume->labeling_unrealisable},
                          {"planarity_residual_rel", volume->planarity_residual_rel},
                          {"inverted_tets", volume->n_inverted_tets},
                          {"flipped_triangles", volume->n_flipped_faces},
                          {"flipped_triangles_before_improvement", volume->n_flipped_faces_initial},
                          {"split_chords", volume->n_split_chords},
                          {"split_long_edges", volume->surface_refinement.n_split_edges},
                          {"triangles", volume->surface.n_faces()},
                          {"absorbed_small_charts", volume->small_charts.n_absorbed},
                          {"boundary_refinement", boundary_refinement_json(volume->boundary_refinement,
                                                                           a.volume.boundary_refinement.enabled)},
                          {"tets", volume->tets.T.rows()},
                          {"angle_distortion", volume->distortion.angle},
                          {"area_distortion", volume->distortion.area},
                          {"stretch", volume->distortion.stretch},
                          {"distortion_degenerate_triangles", volume->distortion.n_degenerate}};
    if (volume->has_hex) {
      const auto& q = volume->quantized;
      const auto& hq = volume->hex_quality;
      report["hex"] = {{"hex_size", q.hex_size},
                       {"hexes", volume->hex.hexes.H.rows()},
                       {"vertices", volume->hex.hexes.V.rows()},
                       {"boundary_quads", volume->hex.boundary_quads.rows()},
                       {"quantised_planes_shifted", q.n_planes_shifted},
                       {"quantised_inverted_tets", q.n_inverted_tets},
                       {"quantised_flipped_triangles", q.n_flipped_faces},
                       {"unlocated_vertices", volume->hex.n_unlocated_vertices},
                       {"located_where_folded", volume->hex_located_where_folded},
                       {"smoothing_inverted_corners_before", volume->hex_smoothing.n_inverted_corners_before},
                       {"smoothing_inverted_corners_after", volume->hex_smoothing.n_inverted_corners_after},
                       {"smoothing_sliding_vertices", volume->hex_smoothing.n_sliding_vertices},
                       {"scaled_jacobian_min", hq.min},
                       {"scaled_jacobian_mean", hq.mean},
                       {"scaled_jacobian_p01", hq.p01},
                       {"inverted_hexes", hq.n_inverted},
                       {"hausdorff_rel", volume->hausdorff_rel},
                       {"surface_to_hex_rel", volume->hausdorff.surface_to_boundary / volume->input_diagonal},
                       {"hex_to_surface_rel", volume->hausdorff.boundary_to_surface / volume->input_diagonal},
                       {"hex_to_surface_mean_rel", volume->hausdorff.mean_boundary_to_surface / volume->input_diagonal}};
    }
  }
  report["seconds"] = times_json(times);
  report["seconds"]["total"] = total.seconds();

  // Everything is computed: only now touch the output folder.
  const fs::path dir = a.output_dir;
  ensure_output_folder(dir);
  io::write_labels(dir / "labeling.txt", result.labels);
  io::write_ply(dir / "labeling.ply", result.surface, label_colors(result.labels));
  if (result.n_refinements > 0) io::write_obj(dir / "surface.obj", result.surface);
  if (volume) {
    io::write_obj(dir / "polycube.obj", volume->polycube);
    io::write_labels(dir / "polycube_labeling.txt", volume->labeling);
    io::write_medit(dir / "polycube_tets.mesh", volume->polycube_tets);
    if (volume->has_hex) {
      io::write_medit(dir / "hex.mesh", volume->hex.hexes, volume->hex.boundary_quads);
      io::write_vtk(dir / "hex.vtk", volume->hex.hexes, {{"scaled_jacobian", volume->hex_scaled_jacobian}});
    }
  }
  if (a.png || a.glb) {
    const std::string name = fs::path(a.input).filename().string();
    render::PictureContent labels;
    labels.title = name + " labelling";
    labels.surfaces.push_back({"labeling", result.surface, result.labels, false});
    write_result_files(dir / "labeling", labels, a.png, a.glb);
    if (volume) {
      render::PictureContent cube;
      cube.title = name + " polycube";
      cube.surfaces.push_back({"polycube", volume->polycube, std::nullopt, true});
      write_result_files(dir / "polycube", cube, a.png, a.glb);
    }
    if (volume && volume->has_hex) {
      render::PictureContent hex;
      hex.title = name + " hex mesh";
      hex.volume = render::PictureContent::Volume{"hex.mesh", render::hex_boundary(volume->hex.hexes),
                                                  volume->hex_scaled_jacobian};
      write_result_files(dir / "hex", hex, a.png, a.glb);
    }
  }
  write_text_atomically(dir / "report.json", report.dump(2) + "\n");

  const auto& f = result.final;
  std::string text = fmt::format(
      "{}: {} ({} triangles{})\n  charts {}  corners {}  boundaries {}  turning points {} -> {}  "
      "fidelity {:.1f} deg mean, {:.1f} max\n  hill climbing {} iterations, {} charts frozen; {:.2f} s\n  "
      "wrote {}\n",
      a.input, result.status, result.surface.n_faces(),
      result.n_refinements > 0 ? fmt::format(", refined {}x", result.n_refinements) : "", f.n_charts,
      f.n_corners, f.n_boundaries, result.initial.n_turning_points, f.n_turning_points, f.fidelity_mean_deg,
      f.fidelity_max_deg, result.hill_climbing.iterations, result.hill_climbing.n_frozen_charts,
      total.seconds(), (dir / "report.json").string());
  print_report(a.as_json, report, text);
  if (f.n_zero_length_edges > 0)
    logger().warn("{} PolyCube edges of zero length (both corners on one plane): no PolyCube embeds this labelling",
                  f.n_zero_length_edges);
  if (!result.converged) {
    logger().warn("{}", result.status);
    return 3;
  }
  return 0;
}

}  // namespace

nlohmann::json labeling_summary_json(const polycut::LabelingSummary& s) {
  return {{"valid", s.valid},
          {"charts", s.n_charts},
          {"corners", s.n_corners},
          {"boundaries", s.n_boundaries},
          {"turning_points", s.n_turning_points},
          {"turning_points_coarse", s.n_turning_points_persistence},
          {"turning_points_strict", s.n_turning_points_strict},
          {"opposite_edge_adjacencies", s.n_opposite_edge_adjacencies},
          {"opposite_vertex_adjacencies", s.n_opposite_vertex_adjacencies},
          {"charts_with_fewer_than_4_neighbours", s.n_charts_with_few_neighbours},
          {"corners_with_valence_not_3", s.n_corners_bad_valence},
          {"zero_length_edges", s.n_zero_length_edges},
          {"realisable", s.realisable},
          {"unrealisable_faces_and_corners", s.n_unrealisable_faces},
          {"fidelity_mean_deg", s.fidelity_mean_deg},
          {"fidelity_max_deg", s.fidelity_max_deg}};
}

void register_polycube(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* command = app.add_subcommand("polycube", "PolyCut: a valid, all-monotone PolyCube labelling (thesis ch. 2)");
  auto a = std::make_shared<PolycubeArguments>();
  auto& hc = a->options.hill_climbing;
  command->add_option("MESH", a->input, "closed manifold triangle mesh (.obj .off .ply .stl)")->required();
  command->add_option("-o,--output", a->output_dir, "output folder (labeling.txt, labeling.ply, report.json)")->required();
  command->add_option("--stage", a->stage, "stop after: labeling, polycube, hex (the whole pipeline)")
      ->check(CLI::IsMember({"labeling", "polycube", "hex"}))->capture_default_str();
  command->add_option("--compactness,-c", a->options.graph_cut.compactness, "c of Eq. 2.1 (more: fewer charts)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  command->add_option("--compactness-retries", a->compactness_retries,
                      "when no PolyCube realises the labelling, label again at up to this many other compactness "
                      "values (c x 5/6, 7/6, 2/3, 4/3) and keep the first realisable one; 0: never")
      ->check(CLI::Range(0, 4));
  command->add_option("--coarser-retries", a->coarser_retries,
                      "when no valid monotone labelling is found, label again at up to this many coarser compactness "
                      "values (c x 2, 4) and keep the first that converges; 0: never")
      ->check(CLI::Range(0, 2));
  command->add_option("--strategy", a->strategy, "hill-climbing communication: fast, restart, auto")
      ->check(CLI::IsMember({"fast", "restart", "auto"}))->capture_default_str();
  command->add_option("--labeling", a->labeling_file, "start from this labelling (one label per triangle)");
  command->add_option("--bias-delta", hc.bias_delta, "hill-climbing bias per step (delta, §2.4.2)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  command->add_option("--max-iterations", hc.max_iterations, "hill-climbing iteration cap")
      ->check(CLI::PositiveNumber)->capture_default_str();
  command->add_option("--max-seconds", hc.max_seconds, "hill-climbing time cap")
      ->check(CLI::PositiveNumber)->capture_default_str();
  command->add_flag("--no-straightening{false}", hc.straighten_boundaries,
                    "the thesis' hill climbing alone, without boundary straightening");
  command->add_option("--min-chart-faces", a->options.small_charts.max_faces,
                      "dissolve valid charts of fewer triangles (and under 0.1% of the area) at the end; 0: keep all")
      ->capture_default_str();
  command->add_flag("--straighten-steps", hc.straighten_in_steps,
                    "experimental: light straightening after every hill-climbing step");
  command->add_option("--hex-size", a->volume.quantization.hex_size,
                      "hex edge length in input units (0: from --hex-count)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  command->add_option("--hex-count", a->volume.quantization.target_hex_count, "hex count aimed at when --hex-size is 0")
      ->check(CLI::PositiveNumber)->capture_default_str();
  command->add_option("--max-edge-hexes", a->volume.surface_refinement.max_edge_in_hexes,
                      "before the volume stages, split surface edges longer than this many hex sizes "
                      "(coarse tessellations: 2; 0: never)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  command->add_option("--tet-volume", a->volume.tet_meshing.max_volume_rel,
                      "TetGen volume bound, x the regular tet of the mean surface edge")
      ->check(CLI::PositiveNumber)->capture_default_str();
  command->add_option("--hex-padding", a->volume.hex_meshing.padding,
                      "boundary padding layer thickness in grid units, [0, 0.5) (0: none)")
      ->check(CLI::Range(0.0, 0.49))->capture_default_str();
  command->add_option("--absorb-charts", a->volume.small_charts.max_faces,
                      "before the PolyCube, charts of at most this many triangles take a neighbour's label "
                      "when the labelling stays valid (0: never)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  command->add_option("--hex-slide-reach", a->volume.hex_smoothing.slide_reach,
                      "how far a hex boundary vertex may slide on the input, x its shortest hex edge")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  command->add_flag("!--no-hex-sliding", a->volume.hex_smoothing.slide_boundary,
                    "keep the hex boundary vertices where the map puts them (no sliding on the input)");
  command->add_flag("!--no-refine", a->options.refine_when_needed, "never refine a mesh too coarse to label");
  command->add_flag("--boundary-refinement,!--no-boundary-refinement", a->volume.boundary_refinement.enabled,
                    "re-cut the boundaries on the tentative PolyCube before positioning it (§2.4.3, Eq. 2.5; off by "
                    "default, see docs/polycut_volume.md)");
  command->add_flag("--json", a->as_json, "print the report as JSON on stdout");
  command->add_flag("--png", a->png, "also write labeling.png (and polycube.png, hex.png) into the output folder");
  command->add_flag("--glb", a->glb, "also write labeling.glb (and polycube.glb, hex.glb) into the output folder");
  set_command_body(command, [a] { return run_polycube(*a); });
}

}  // namespace polyskel::cli
