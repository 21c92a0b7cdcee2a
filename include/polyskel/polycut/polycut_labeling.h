// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The PolyCut labelling pipeline (thesis §2.3-2.4.2): graph cut (§2.4.1), validity repair
/// (corner splitting §2.4.1, chart merging §2.4.2), hill climbing until every boundary is
/// monotone (§2.4.2). The one call most users need for a labelling.
///
/// Beyond the thesis: a mesh too coarse to carry a valid labelling (a CAD tessellation
/// whose corners have no triangles to spare) is refined by 1-to-4 splits, which keep the
/// geometry exactly, and labelled again; the result then refers to the refined surface.

#include <string>
#include <vector>

#include "polyskel/core/progress.h"
#include "polyskel/core/timer.h"
#include "polyskel/polycut/boundary_straightening.h"
#include "polyskel/polycut/graphcut_labeling.h"
#include "polyskel/polycut/hill_climbing.h"
#include "polyskel/polycut/validity_repair.h"

namespace polyskel::polycut {

struct PolycubeLabelingOptions {
  GraphCutLabelingOptions graph_cut;
  ValidityRepairOptions repair;
  HillClimbingOptions hill_climbing;
  SmallChartOptions small_charts;   ///< beyond the thesis: charts of a few triangles dissolved at the end
  /// Beyond the thesis: boundaries re-cut with the plain energy within this many mean edge
  /// lengths at the end (polish_boundaries); 0: off.
  double polish_radius_in_edges = 4.0;
  /// Beyond the thesis: when the search ends valid and monotone with a zero-length PolyCube
  /// edge (no PolyCube realises it), search again from there counting such edges as defects
  /// (labeling_defects.h).
  bool remove_zero_length_edges = true;
  /// Beyond the thesis: when the search ends valid, monotone and without zero-length edges but
  /// no PolyCube realises the labelling (polycube_realisability), search a third time counting
  /// the faces and corners that cannot be embedded as defects; kept only if it ends realisable.
  bool remove_unrealisable_faces = true;
  int max_realisability_iterations = 150;  ///< iteration cap of that third search
  /// Beyond the thesis: when the result at the requested compactness c is valid and monotone
  /// but no PolyCube realises it (even after the third search), label again at c times each of
  /// these factors in turn and keep the first realisable result. The compactness weighs the
  /// charts' boundaries against fidelity (Eq. 2.1), so a nearby c gives another chart layout
  /// around the same features; the thesis picks c by hand per model for the same reason (4 for
  /// bimba and lion, 4.5 for the armadillo, §2.6). Nearest factors first, and of two equally
  /// near the lower c first: more charts follow the surface more closely (chinese lion: c = 2.5
  /// realisable with 14 charts at 43.6 degrees mean fidelity, c = 3.5 with 8 at 48.3). Empty:
  /// never retry. The retries skip the third search (minutes when it fails, a retry seconds).
  std::vector<double> compactness_retry_factors = {5.0 / 6.0, 7.0 / 6.0, 2.0 / 3.0, 4.0 / 3.0};
  /// Beyond the thesis: when no valid, monotone labelling is found at the requested c (the
  /// search stops at its caps with turning points or invalid charts left) and the mesh is not
  /// one to refine, label again at c times each of these factors in turn, the whole pipeline
  /// each time, and keep the first valid, monotone result. A larger c weighs the boundaries
  /// more (Eq. 2.1): features smaller than the shape's parts (a cheek bulging out of a face)
  /// stop making charts of their own, and with them go the boundaries that cannot be monotone
  /// (§2.6: "the higher the value of c, the less boundaries"). One octave at a time; the
  /// labelling at c stays when none converges. Empty: never.
  std::vector<double> coarser_retry_factors = {2.0, 4.0};
  bool refine_when_needed = true;   ///< 1-to-4 refinement when no valid labelling is found
  int max_refinements = 3;
  /// Only meshes this coarse are refined: a fine mesh that fails needs a better search, not
  /// more triangles.
  int max_refined_faces = 60000;
};

/// Statistics of one labelling, as reported (and as the independent checker computes them).
struct LabelingSummary {
  int n_charts = 0;
  int n_corners = 0;
  int n_boundaries = 0;
  int n_turning_points = 0;              ///< our detector (graph-cut rule or persistence)
  int n_turning_points_persistence = 0;  ///< the checker's "coarse" count
  int n_turning_points_strict = 0;       ///< every reversal of a non-flat edge
  int n_opposite_edge_adjacencies = 0;
  int n_opposite_vertex_adjacencies = 0;
  int n_charts_with_few_neighbours = 0;
  int n_corners_bad_valence = 0;
  /// Boundaries whose PolyCube edge has zero length (zero_length_boundaries): valid by §2.3 and
  /// the checker, yet not embeddable; the search removes them like turning points.
  int n_zero_length_edges = 0;
  /// Beyond §2.3: does some order of the PolyCube's planes turn every face as an embedded face,
  /// with at most one reflex angle per corner (polycube_realisability)? "yes", "no", "unknown"
  /// (search budget), or "not checked" on an invalid labelling. A valid "no" cannot be mapped
  /// without flips.
  std::string realisable = "not checked";
  int n_unrealisable_faces = 0;  ///< faces and corners the best orientation found leaves wrong
  bool valid = false;
  double fidelity_mean_deg = 0.0;        ///< area-weighted mean angle normal/label
  double fidelity_max_deg = 0.0;
};

LabelingSummary summarize_labeling(const TriMesh& mesh, const Labeling& labels,
                                   const TurningPointOptions& options = {});

struct PolycubeLabelingResult {
  TriMesh surface;                 ///< the labelled surface: the input, or its refinement
  Labeling labels;                 ///< one label per triangle of `surface`
  int n_refinements = 0;           ///< 1-to-4 refinements applied (0: surface == input)
  bool flipped_orientation = false;///< input faces were oriented inwards (labels use outward normals)
  bool converged = false;          ///< valid, every boundary monotone, no zero-length edge
  std::string status;              ///< "valid and monotone", or why not
  LabelingSummary initial;         ///< after the first graph cut
  LabelingSummary final;
  HillClimbingResult hill_climbing;
  int n_small_charts_removed = 0;  ///< charts dissolved after the search (SmallChartOptions)
  int n_boundaries_polished = 0;   ///< boundaries moved by polish_boundaries
  /// The third search (remove_unrealisable_faces): "not needed", "realisable" (it found a
  /// realisable labelling) or "not solved" (the second search's labelling is kept).
  std::string realisability_search = "not needed";
  /// The compactness of the kept labelling: graph_cut.compactness, or the retry that found a
  /// realisable one (compactness_retry_factors).
  double compactness_used = 0.0;
  std::vector<double> compactness_tried;  ///< every compactness labelled, in order
  ValidityRepairStats repair;
  StageTimes stage_seconds;
};

/// Labels a closed manifold mesh. @throws TopologyError when it is not closed and manifold.
PolycubeLabelingResult compute_polycube_labeling(const TriMesh& mesh,
                                                 const PolycubeLabelingOptions& options = {},
                                                 const ProgressCallback& progress = {});

/// Continues from an existing labelling of `mesh` (checks it, repairs it, hill-climbs).
PolycubeLabelingResult refine_polycube_labeling(const TriMesh& mesh, const Labeling& labels,
                                                const PolycubeLabelingOptions& options = {},
                                                const ProgressCallback& progress = {});

}  // namespace polyskel::polycut
