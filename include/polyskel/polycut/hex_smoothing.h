// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Untangling and smoothing of the PolyCube hex mesh (hex_meshing.h): the interior hex vertices
/// minimise the foldover-free energy (map_distortion.h, MapEnergyOptions) of the eight corner
/// tets of every hex — corner c and its three edge neighbours, whose determinant is the corner
/// Jacobian of the scaled Jacobian — against the corner of a cube of the mean hex size. With the
/// input surface given (HexBoundarySupport), the boundary vertices slide on it: a vertex on one
/// PolyCube face moves in the tangent plane of its input chart, a vertex on a PolyCube edge along
/// the tangent of the curve between its two charts where the input is creased there (else on the
/// surface, as do corners on smooth parts), then all are projected back (closest point on that
/// chart, curve or the surface), `slide_rounds` times. PolyCube corners where three creases meet
/// stay; a corner on a crease that is no corner of the input (one or two of its chart pairs
/// creased) slides on the surface in the worst-hex search only, where its quads come no further
/// from the input. Without it, the boundary vertices stay where the map put them, on the input surface.
///
/// References:
///  - V. Garanzha et al., "Foldover-free maps in 50 lines of code", ACM TOG 40(4), 2021 (energy).
///  - P. Knupp, "Achieving finite element mesh quality via optimization of the Jacobian matrix
///    norm and associated quantities", IJNME 48, 2000 (hex quality through its corner tets).
///
/// Deviation: not in the thesis (§2.5 meshes the map as computed); common practice for PolyCube
/// hex meshes since Gregson et al. 2011.

#include "polyskel/polycut/hex_meshing.h"
#include "polyskel/polycut/labeling.h"
#include "polyskel/polycut/map_distortion.h"

namespace polyskel::polycut {

struct HexSmoothingOptions {
  bool enabled = true;
  /// Only hexes with a scaled Jacobian below this, and `rings` rings of hexes around them, move
  /// (1 or more: the whole mesh). Measured on spot: the same minimum at a fraction of the cost.
  double quality_threshold = 0.5;
  int rings = 2;
  /// Shape term dominant: the scaled Jacobian measures shape, sizes follow the map.
  MapEnergyOptions energy{.theta = 0.1, .max_outer_iterations = 30, .max_lbfgs_iterations = 100, .max_untangled_iterations = 5};
  /// Boundary vertices slide on the input (needs HexBoundarySupport). The poor hexes are boundary
  /// hexes whose boundary corners the map fixes; measured in docs/polycut_volume.md.
  bool slide_boundary = true;
  /// Tangent optimisation + projection rounds when sliding.
  int slide_rounds = 3;
  /// A sliding vertex stays within this fraction of its shortest hex edge of where the map put it
  /// (free sliding lets the quads grow over curved tips: measured in docs/polycut_volume.md).
  double slide_reach = 0.3;
  /// Where the input's normals on the two sides of a chart boundary differ by more than this, the
  /// boundary is a crease: its hex vertices slide along it and corners where three creases meet
  /// stay (a corner with one or two creased chart pairs moves only in the worst-hex search,
  /// never away from the input). Elsewhere PolyCube edge and corner vertices slide on the
  /// surface like the others.
  double feature_angle_deg = 30.0;
  /// Then sweeps of a greedy search raising the minimum scaled Jacobian around the hexes below
  /// `worst_hex_threshold` (each vertex along its allowed directions; 0 sweeps: off).
  int worst_hex_sweeps = 20;
  double worst_hex_threshold = 0.4;
  /// In that search (with the input given), a sliding vertex may go this fraction of its mean
  /// hex edge length from where the map put it, provided its boundary quads stay within
  /// max(their distance to the input before the move, `fidelity_tolerance` x the input's bounding
  /// box diagonal), both ways (0: the search keeps `slide_reach` and no such check).
  double worst_hex_reach = 1.0;
  double fidelity_tolerance = 0.005;
  /// Rounds of that search followed by the fidelity pass (2: the search runs again where the
  /// fidelity pass left hexes at its floor; rocker arm SJ min 0.388 -> 0.398, spot 0.321 -> 0.328,
  /// docs/polycut_volume.md session 8).
  int search_rounds = 2;
  /// After each search: the vertices within `patch_rings` rings of each group of hexes below
  /// `worst_hex_threshold` move together, maximising the soft minimum of their hexes' corner
  /// scaled Jacobians (-(1/beta) log sum exp(-beta SJ), beta 20 to 200), each coordinate within
  /// `patch_reach` of its mean hex edge per round, sliders projected back onto the input after
  /// each of `patch_rounds` rounds (0: off). Kept when the group's minimum rises (the same
  /// fidelity guard as the search).
  int patch_rounds = 3;
  int patch_rings = 1;
  double patch_reach = 0.125;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

/// The input surface under the hex boundary (the surface the PolyCube was computed on).
struct HexBoundarySupport {
  const TriMesh& surface;
  const Labeling& labeling;
  const Eigen::VectorXi& chart_of_face;
  /// Hex vertices in the quantised PolyCube (HexMeshingResult::grid_V): the label of each
  /// boundary quad is its PolyCube normal.
  const Eigen::MatrixX3d& grid_V;
};

struct HexSmoothingStats {
  int n_inverted_corners_before = 0;  ///< corner tets with determinant <= 0
  int n_inverted_corners_after = 0;
  int n_free_vertices = 0;     ///< interior vertices that move
  int n_sliding_vertices = 0;  ///< boundary vertices that slide on the input
  int n_worst_hex_moves = 0;   ///< accepted moves of the worst-hex search
  int n_fidelity_moves = 0;    ///< accepted moves bringing the hex boundary closer to the input
  int n_patch_moves = 0;       ///< groups of poor hexes whose vertices moved together (kept)
};

/// Moves the vertices of `hexes` that are on no quad of `boundary_quads`, near poor hexes; the
/// result is never worse (fewer inverted corners, or as many and a larger minimum scaled Jacobian).
HexSmoothingStats smooth_hex_mesh(HexMesh& hexes, const QuadMatrix& boundary_quads, const HexSmoothingOptions& options = {});
/// Also slides the boundary vertices near poor hexes on `support` (options.slide_boundary).
HexSmoothingStats smooth_hex_mesh(HexMesh& hexes, const QuadMatrix& boundary_quads, const HexBoundarySupport& support,
                                  const HexSmoothingOptions& options = {});

}  // namespace polyskel::polycut
