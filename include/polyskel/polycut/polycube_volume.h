// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Pipeline header of the volumetric half of PolyCut (thesis §2.4.3 deformation, §2.5): from a
/// closed surface and a valid polycube labelling to the tet mesh, the exact PolyCube and the
/// map onto it, then (optionally) the quantised PolyCube and the hex mesh (§2.5, Fig. 2.15).
///
/// References: see tet_meshing.h, polycube_deformation.h, polycube_positioning.h, surface_map.h,
/// polycube_quantization.h, hex_meshing.h, hex_quality.h, map_distortion.h.

#include "polyskel/core/progress.h"
#include "polyskel/core/timer.h"
#include "polyskel/polycut/boundary_refinement.h"
#include "polyskel/polycut/hex_meshing.h"
#include "polyskel/polycut/hex_quality.h"
#include "polyskel/polycut/hex_smoothing.h"
#include "polyskel/polycut/map_distortion.h"
#include "polyskel/polycut/small_chart_absorption.h"
#include "polyskel/polycut/surface_map.h"
#include "polyskel/polycut/surface_refinement.h"

namespace polyskel::polycut {

struct PolycubeVolumeOptions {
  SmallChartAbsorptionOptions small_charts;
  /// Long edges split down to the hex size before the volume stages (surface_refinement.h).
  SurfaceRefinementOptions surface_refinement;
  TetMeshingOptions tet_meshing;
  /// §2.4.3 boundary refinement (Eq. 2.5) on the tentative PolyCube, before the positioning.
  BoundaryRefinementOptions boundary_refinement;
  PolycubePositioningOptions positioning;
  SurfaceMapOptions surface_map;
  PolycubeQuantizationOptions quantization;
  HexMeshingOptions hex_meshing;
  HexSmoothingOptions hex_smoothing;
  /// false: stop after the PolyCube and its map (no quantisation, hex mesh nor hex metrics).
  bool build_hex_mesh = true;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct PolycubeVolumeResult {
  TriMesh surface;           ///< the input with its long edges and chart chords split: same geometry
  Labeling labeling;         ///< its labelling (the input's after absorb_small_charts; split triangles keep their label)
  SmallChartAbsorptionStats small_charts;
  SurfaceRefinementStats surface_refinement;
  BoundaryRefinementResult boundary_refinement;
  int n_split_chords = 0;
  TetMesh tets;              ///< tet mesh of the input interior (surface vertices first)
  TetMesh polycube_tets;     ///< the same tets at their PolyCube positions: the volumetric map
  TriMesh polycube;          ///< the PolyCube surface: `surface` connectivity, mapped positions
  Eigen::VectorXi chart_of_face;
  std::vector<PolycubePlane> planes;
  int n_charts = 0;
  int n_corners = 0;                 ///< surface vertices on three planes
  int n_polycube_edges = 0;
  int n_degenerate_polycube_edges = 0;
  int n_faces_misturned = 0;         ///< faces the soft solution oriented wrongly (polycube_edge_orientation.h)
  int n_faces_misturned_after = 0;   ///< ... left after the orientation repair
  int n_plane_pairs_reoriented = 0;  ///< plane pairs whose order the repair reversed
  bool labeling_unrealisable = false;  ///< proven: no PolyCube realises the labelling (see positioning)
  double planarity_residual_rel = 0.0;   ///< max distance chart vertex - plane / input bbox diagonal
  int n_inverted_tets = 0;               ///< in polycube_tets
  int n_flipped_faces = 0;               ///< PolyCube triangles not facing their label direction
  int n_flipped_faces_initial = 0;       ///< the same before the map improvement
  double normal_deviation_input_deg = 0.0;
  double normal_deviation_deformed_deg = 0.0;
  double normal_deviation_soft_deg = 0.0;
  MapDistortion distortion;              ///< of the surface map input -> PolyCube
  // Hex stage (build_hex_mesh):
  bool has_hex = false;
  PolycubeQuantizationResult quantized;  ///< grid-unit PolyCube (V), hex size, plane integers
  HexMeshingResult hex;                  ///< the hex mesh on the input (smoothed), its boundary quads
  HexSmoothingStats hex_smoothing;
  /// The hex mesh kept is the retry located through the exact inverse where the quantised tets
  /// fold (HexMeshingOptions::retry_where_folded).
  bool hex_located_where_folded = false;
  Eigen::VectorXd hex_scaled_jacobian;   ///< per hex
  ScaledJacobianStats hex_quality;
  HausdorffDistance hausdorff;           ///< hex boundary vs input (absolute)
  double hausdorff_rel = 0.0;            ///< hausdorff.symmetric() / input bbox diagonal
  double input_diagonal = 0.0;           ///< bounding-box diagonal of the input surface
  StageTimes times;  ///< "tet meshing", "positioning", "surface map", "quantisation", "hex meshing", "hex metrics"
};

/// Runs tet meshing, positioning and the surface map; then quantisation and the hex mesh.
/// @pre surface closed, manifold, outward oriented, not self-intersecting; labeling a valid
///   polycube labelling of it (one label per triangle, labeling.h).
/// @throws InvalidInputError, TopologyError (self-intersection), SolverError.
PolycubeVolumeResult run_polycube_volume(const TriMesh& surface, const Labeling& labeling,
                                         const PolycubeVolumeOptions& options = {},
                                         const ProgressCallback& progress = {});

/// The hex stage alone (quantisation, hex mesh, smoothing, metrics) on a result of
/// run_polycube_volume with build_hex_mesh = false (surface, labeling, tets, polycube_tets, planes,
/// chart_of_face, input_diagonal): fills the hex fields and appends their stage times. Lets a
/// stored map be re-meshed without recomputing it.
void build_polycube_hex_mesh(PolycubeVolumeResult& result, const PolycubeVolumeOptions& options = {},
                             const ProgressCallback& progress = {});

}  // namespace polyskel::polycut
