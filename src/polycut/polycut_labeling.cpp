// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/polycut_labeling.h"

#include <cmath>
#include <numbers>

#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/geometry/subdivision.h"
#include "polyskel/geometry/topology_report.h"
#include "polyskel/polycut/polycube_edge_orientation.h"

namespace polyskel::polycut {

LabelingSummary summarize_labeling(const TriMesh& mesh, const Labeling& labels,
                                   const TurningPointOptions& options) {
  const auto adjacency = geometry::build_adjacency(mesh);
  const ChartAnalysis analysis = analyze_charts(mesh, adjacency, labels);
  LabelingSummary s;
  s.n_charts = analysis.n_charts();
  s.n_corners = static_cast<int>(analysis.corners.size());
  s.n_boundaries = static_cast<int>(analysis.boundaries.size());
  for (const auto& m : analyze_monotonicity(mesh, analysis, options)) {
    s.n_turning_points += m.n_turning_points;
    s.n_turning_points_persistence += m.n_turning_points_persistence;
    s.n_turning_points_strict += m.n_turning_points_strict;
  }
  s.n_opposite_edge_adjacencies = analysis.n_opposite_edge_adjacencies;
  s.n_opposite_vertex_adjacencies = analysis.n_opposite_vertex_adjacencies;
  s.n_charts_with_few_neighbours = analysis.n_charts_with_few_neighbours;
  s.n_corners_bad_valence = analysis.n_corners_bad_valence;
  s.n_zero_length_edges = static_cast<int>(zero_length_boundaries(analysis).size());
  s.valid = analysis.valid();
  if (s.valid) {
    const PolycubeRealisability r = polycube_realisability(mesh, labels);
    s.realisable = r.unknown ? "unknown" : r.realisable ? "yes" : "no";
    s.n_unrealisable_faces = r.n_bad_faces + r.n_bad_corners;
  }
  const Eigen::MatrixX3d N = geometry::face_normals(mesh);
  const Eigen::VectorXd A = geometry::face_areas(mesh);
  double weighted = 0.0, total = 0.0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    if (!(A(f) > 0.0)) continue;
    const double dot = std::clamp(N.row(f).dot(label_direction(labels(f)).transpose()), -1.0, 1.0);
    const double angle = std::acos(dot) * 180.0 / std::numbers::pi;
    weighted += angle * A(f);
    total += A(f);
    s.fidelity_max_deg = std::max(s.fidelity_max_deg, angle);
  }
  s.fidelity_mean_deg = total > 0.0 ? weighted / total : 0.0;
  return s;
}

namespace {

/// "3 turning points", "1 zero-length PolyCube edge", or both.
std::string defects_left(const LabelingSummary& s) {
  auto count = [](int n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); };
  std::string text;
  if (s.n_turning_points > 0) text = count(s.n_turning_points, "turning point");
  if (s.n_zero_length_edges > 0)
    text += (text.empty() ? "" : " and ") + count(s.n_zero_length_edges, "zero-length PolyCube edge");
  return text;
}

void require_closed_manifold(const TriMesh& mesh) {
  if (mesh.n_faces() == 0) throw TopologyError("the mesh has no triangles");
  const auto report = geometry::compute_topology_report(mesh);
  const std::string defect = report.first_defect();
  if (!defect.empty()) throw TopologyError("a PolyCube needs a closed manifold mesh: " + defect);
  if (report.n_degenerate_faces > 0)
    logger().warn("{} degenerate triangles: they take their neighbours' labels", report.n_degenerate_faces);
}

/// The hill climbing from `labels`, then the small-chart removal and the polish; the stages'
/// times are appended, the result and its summary replace those of `result`.
void search_and_clean(const TriMesh& surface, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
                      const Labeling& labels, const HillClimbingOptions& search, const PolycubeLabelingOptions& options,
                      const ProgressCallback& progress, PolycubeLabelingResult& result) {
  Timer timer;
  result.hill_climbing = hill_climb_labeling(surface, adjacency, problem, labels, search, progress);
  result.stage_seconds.emplace_back("hill_climbing", timer.seconds());
  result.labels = result.hill_climbing.labels;
  timer.reset();
  result.n_small_charts_removed +=
      remove_small_charts(surface, adjacency, problem, result.labels, options.small_charts, search.turning_points);
  result.stage_seconds.emplace_back("small_charts", timer.seconds());
  timer.reset();
  if (options.polish_radius_in_edges > 0.0)
    result.n_boundaries_polished += polish_boundaries(surface, adjacency, problem, result.labels,
                                                      options.polish_radius_in_edges, search.turning_points);
  result.stage_seconds.emplace_back("polish", timer.seconds());
  result.final = summarize_labeling(surface, result.labels, search.turning_points);
}

/// Another hill climbing (and clean-up) from the current labels with `search`; its counts are
/// added to the earlier search's.
void search_again(const TriMesh& surface, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
                  const HillClimbingOptions& search, const PolycubeLabelingOptions& options,
                  const ProgressCallback& progress, PolycubeLabelingResult& result) {
  const HillClimbingResult first = result.hill_climbing;
  const Labeling start = result.labels;
  search_and_clean(surface, adjacency, problem, start, search, options, progress, result);
  result.hill_climbing.iterations += first.iterations;
  result.hill_climbing.n_frozen_charts += first.n_frozen_charts;
  result.hill_climbing.n_restarts += first.n_restarts;
  result.hill_climbing.n_thawed_charts += first.n_thawed_charts;
  result.hill_climbing.n_dissolved_charts += first.n_dissolved_charts;
  result.hill_climbing.n_straightened += first.n_straightened;
  result.hill_climbing.n_flipped_charts += first.n_flipped_charts;
  result.hill_climbing.used_restart = result.hill_climbing.used_restart || first.used_restart;
}

bool valid_monotone_without_zero_length_edges(const LabelingSummary& s) {
  return s.valid && s.n_turning_points == 0 && s.n_zero_length_edges == 0;
}

/// What a search that may fail changes in the result (its stage times stay: they were spent).
struct SearchOutcome {
  Labeling labels;
  LabelingSummary final;
  HillClimbingResult hill_climbing;
  int n_small_charts_removed = 0, n_boundaries_polished = 0;

  static SearchOutcome of(const PolycubeLabelingResult& r) {
    return {r.labels, r.final, r.hill_climbing, r.n_small_charts_removed, r.n_boundaries_polished};
  }
  void restore(PolycubeLabelingResult& r) const {
    const int iterations = r.hill_climbing.iterations;
    r.labels = labels;
    r.final = final;
    r.hill_climbing = hill_climbing;
    r.hill_climbing.iterations = iterations;  // the failed search's iterations were run
    r.n_small_charts_removed = n_small_charts_removed;
    r.n_boundaries_polished = n_boundaries_polished;
  }
};

/// One labelling attempt on a fixed surface.
void label_surface(const TriMesh& surface, const Labeling* start, const PolycubeLabelingOptions& options,
                   const ProgressCallback& progress, PolycubeLabelingResult& result) {
  Timer timer;
  const auto adjacency = geometry::build_adjacency(surface);
  const PolycubeEnergy problem(surface, adjacency, options.graph_cut);
  Labeling labels;
  if (start != nullptr) {
    labels = *start;
  } else {
    report_progress(progress, "graph cut", 0.0);
    labels = compute_graphcut_labeling(surface, adjacency, options.graph_cut);
  }
  result.stage_seconds.emplace_back("graph_cut", timer.seconds());
  result.initial = summarize_labeling(surface, labels, options.hill_climbing.turning_points);
  result.n_small_charts_removed = 0;
  result.n_boundaries_polished = 0;
  result.realisability_search = "not needed";

  timer.reset();
  result.repair = repair_validity(surface, adjacency, problem, labels, {}, options.repair);
  result.stage_seconds.emplace_back("validity_repair", timer.seconds());

  search_and_clean(surface, adjacency, problem, labels, options.hill_climbing, options, progress, result);
  if (options.remove_zero_length_edges && result.final.valid && result.final.n_turning_points == 0 &&
      result.final.n_zero_length_edges > 0) {
    logger().info("{} zero-length PolyCube edges: searching again with them as defects", result.final.n_zero_length_edges);
    HillClimbingOptions second = options.hill_climbing;
    second.zero_length_edges_are_defects = true;
    search_again(surface, adjacency, problem, second, options, progress, result);
  }
  if (options.remove_unrealisable_faces && valid_monotone_without_zero_length_edges(result.final) &&
      (result.final.realisable == "no" || result.final.realisable == "unknown")) {
    logger().info("valid and monotone, but no PolyCube realises it ({} faces and corners cannot be embedded): "
                  "searching again with them as defects", result.final.n_unrealisable_faces);
    HillClimbingOptions third = options.hill_climbing;
    third.zero_length_edges_are_defects = true;
    third.unrealisable_faces_are_defects = true;
    // A cap well below the first search's: measured on the shared models, the labellings it
    // solves are solved in its first few stalls, the others would spend minutes for nothing.
    third.max_iterations = std::min(third.max_iterations, options.max_realisability_iterations);
    const SearchOutcome before = SearchOutcome::of(result);
    search_again(surface, adjacency, problem, third, options, progress, result);
    const bool solved = valid_monotone_without_zero_length_edges(result.final) && result.final.realisable == "yes";
    result.realisability_search = solved ? "realisable" : "not solved";
    logger().info("third search: {} after {} iterations", solved ? "realisable" : "not solved, the second search's labelling is kept",
                  result.hill_climbing.iterations - before.hill_climbing.iterations);
    if (!solved) before.restore(result);
  }
  result.converged = valid_monotone_without_zero_length_edges(result.final);
}

bool realisable(const PolycubeLabelingResult& r) { return r.converged && r.final.realisable == "yes"; }

/// A retry's labelling replaces `result`, which keeps its surface, refinements, orientation and
/// the list of compactness values tried (the retries' times are one stage of their own).
void adopt_retry(PolycubeLabelingResult& attempt, PolycubeLabelingResult& result) {
  attempt.surface = std::move(result.surface);
  attempt.n_refinements = result.n_refinements;
  attempt.flipped_orientation = result.flipped_orientation;
  attempt.compactness_tried = std::move(result.compactness_tried);
  attempt.stage_seconds.clear();
  result = std::move(attempt);
}

/// Beyond the thesis (PolycubeLabelingOptions::compactness_retry_factors): labels `result`'s
/// surface again from the graph cut at other compactness values, without the third search, and
/// keeps the first realisable labelling; `result` is unchanged when none is. From the graph cut
/// even when the first attempt started from a given labelling: that one was searched at length
/// and stays unrealisable, a new chart layout is what the retry is for. Its time is one stage.
void retry_other_compactness(const PolycubeLabelingOptions& options, const ProgressCallback& progress,
                             PolycubeLabelingResult& result, StageTimes& times) {
  Timer timer;
  for (const double factor : options.compactness_retry_factors) {
    PolycubeLabelingOptions retry = options;
    retry.graph_cut.compactness = options.graph_cut.compactness * factor;
    retry.remove_unrealisable_faces = false;
    logger().info("no PolyCube realises the labelling at compactness {:.3g}: labelling again at {:.3g}",
                  result.compactness_used, retry.graph_cut.compactness);
    PolycubeLabelingResult attempt;
    label_surface(result.surface, nullptr, retry, progress, attempt);
    result.compactness_tried.push_back(retry.graph_cut.compactness);
    if (!realisable(attempt)) continue;
    attempt.compactness_used = retry.graph_cut.compactness;
    adopt_retry(attempt, result);
    break;
  }
  times.emplace_back("compactness_retries", timer.seconds());
}

/// Why the labelling at the requested compactness did not converge, for the status line.
std::string failure_reason(const PolycubeLabelingResult& r) {
  return !r.final.valid ? "labelling invalid (" + r.hill_climbing.stop_reason + ")"
                        : defects_left(r.final) + " left (" + r.hill_climbing.stop_reason + ")";
}

/// Beyond the thesis (PolycubeLabelingOptions::coarser_retry_factors): when `result` did not
/// converge, labels its surface again from the graph cut at coarser compactness values, the
/// whole search each time (and the nearby retries when a coarser labelling converges but no
/// PolyCube realises it), and keeps the first converged labelling; `result` is unchanged when
/// none converges.
void retry_coarser(const PolycubeLabelingOptions& options, const ProgressCallback& progress,
                   PolycubeLabelingResult& result, StageTimes& times) {
  Timer timer;
  for (const double factor : options.coarser_retry_factors) {
    PolycubeLabelingOptions coarser = options;
    coarser.graph_cut.compactness = options.graph_cut.compactness * factor;
    logger().info("no valid monotone labelling at compactness {:.3g}: labelling again at {:.3g}",
                  options.graph_cut.compactness, coarser.graph_cut.compactness);
    PolycubeLabelingResult attempt;
    label_surface(result.surface, nullptr, coarser, progress, attempt);
    attempt.compactness_used = coarser.graph_cut.compactness;
    attempt.compactness_tried = {coarser.graph_cut.compactness};
    StageTimes nearby;
    if (attempt.converged && !realisable(attempt) && !coarser.compactness_retry_factors.empty()) {
      attempt.surface = result.surface;
      retry_other_compactness(coarser, progress, attempt, nearby);
    }
    result.compactness_tried.insert(result.compactness_tried.end(), attempt.compactness_tried.begin(),
                                    attempt.compactness_tried.end());
    if (!attempt.converged) continue;
    adopt_retry(attempt, result);
    break;
  }
  times.emplace_back("coarser_retries", timer.seconds());
}

PolycubeLabelingResult run_pipeline(const TriMesh& input, const Labeling* start,
                                    const PolycubeLabelingOptions& options, const ProgressCallback& progress) {
  options.graph_cut.validate();
  require_closed_manifold(input);
  PolycubeLabelingResult result;
  result.surface = input;
  if (geometry::signed_volume(input) < 0.0) {
    // Labels refer to outward normals; keep the input's triangles, only flip their normals.
    result.surface.F.col(1).swap(result.surface.F.col(2));
    result.flipped_orientation = true;
  }
  const Labeling* seed = start;
  StageTimes times;
  while (true) {
    result.compactness_used = options.graph_cut.compactness;
    result.compactness_tried = {options.graph_cut.compactness};
    label_surface(result.surface, seed, options, progress, result);
    times.insert(times.end(), result.stage_seconds.begin(), result.stage_seconds.end());
    if (result.converged && !realisable(result) && !options.compactness_retry_factors.empty())
      retry_other_compactness(options, progress, result, times);
    if (result.converged) break;
    if (!options.refine_when_needed || result.n_refinements >= options.max_refinements ||
        4L * result.surface.n_faces() > options.max_refined_faces)
      break;
    logger().info("no valid monotone labelling on {} triangles: refining 1-to-4", result.surface.n_faces());
    Timer timer;
    result.surface = geometry::subdivide_midpoint(result.surface);
    ++result.n_refinements;
    // Restart from scratch on the refined surface: a coarse failure is a poor seed.
    seed = nullptr;
    result.stage_seconds.clear();
    times.emplace_back("refinement", timer.seconds());
  }
  std::string failure_at_requested;
  if (!result.converged && !options.coarser_retry_factors.empty()) {
    failure_at_requested = failure_reason(result);
    retry_coarser(options, progress, result, times);
  }
  result.stage_seconds = times;
  if (result.flipped_orientation) result.surface.F.col(1).swap(result.surface.F.col(2));
  const std::string why_not_requested =
      !failure_at_requested.empty()
          ? fmt::format("no valid monotone {}labelling at {:.3g}: {}", start != nullptr ? "refinement of the given " : "",
                        options.graph_cut.compactness, failure_at_requested)
          : fmt::format("no PolyCube realises the {}labelling at {:.3g}", start != nullptr ? "given " : "",
                        options.graph_cut.compactness);
  const std::string at_other_compactness =
      result.compactness_used != options.graph_cut.compactness
          ? fmt::format(" {}at compactness {:.3g} ({})", start != nullptr ? "from the graph cut " : "",
                        result.compactness_used, why_not_requested)
          : "";
  result.status = result.converged ? (result.final.realisable == "no" ? "valid and monotone, but no PolyCube realises it" + at_other_compactness
                                                                     : "valid and monotone" + at_other_compactness)
                  : !result.final.valid ? "not converged: labelling invalid (" + result.hill_climbing.stop_reason + ")"
                  : "not converged: " + defects_left(result.final) + " left (" + result.hill_climbing.stop_reason + ")";
  return result;
}

}  // namespace

PolycubeLabelingResult compute_polycube_labeling(const TriMesh& mesh, const PolycubeLabelingOptions& options,
                                                 const ProgressCallback& progress) {
  return run_pipeline(mesh, nullptr, options, progress);
}

PolycubeLabelingResult refine_polycube_labeling(const TriMesh& mesh, const Labeling& labels,
                                                const PolycubeLabelingOptions& options,
                                                const ProgressCallback& progress) {
  if (labels.size() != mesh.n_faces())
    throw InvalidInputError("the labelling has " + std::to_string(labels.size()) + " labels for " +
                            std::to_string(mesh.n_faces()) + " triangles");
  if (labels.size() > 0 && (labels.minCoeff() < 0 || labels.maxCoeff() >= kNumLabels))
    throw InvalidInputError("labels must be in [0,5]");
  return run_pipeline(mesh, &labels, options, progress);
}

}  // namespace polyskel::polycut
