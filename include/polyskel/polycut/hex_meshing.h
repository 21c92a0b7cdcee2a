// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The PolyCube hex mesh (thesis §2.5, Fig. 2.15): the unit cells of the quantised PolyCube
/// (polycube_quantization.h) mapped back onto the input through the volumetric map. Each grid
/// vertex is located in a tet of the quantised PolyCube tet mesh and sent to the same barycentric
/// combination of that tet's input positions (the inverse of the piecewise-linear tet map).
/// Grid vertices on the PolyCube surface lie on a PolyCube triangle, so they land on the
/// corresponding input triangle: the hex boundary is on the input surface.
///
/// References:
///  - Thesis (Livesu), §2.5 and Fig. 2.15 (hex meshes from PolyCut PolyCubes).
///  - J. Gregson, A. Sheffer, E. Zhang, "All-hex mesh generation via volumetric PolyCube
///    deformation", CGF 30(5), 2011 (the grid-and-map-back construction).
///
/// Deviations: the thesis remeshes the PolyCube and slides the result on the input to lower the
/// distortion before meshing; here the map is used as computed (no sliding, no hex smoothing).
/// An optional boundary padding layer (HexMeshingOptions::padding, off by default; common
/// practice since Gregson et al. 2011) adds one hex per boundary quad.

#include "polyskel/polycut/polycube_quantization.h"

namespace polyskel::polycut {

using QuadMatrix = Eigen::Matrix<int, Eigen::Dynamic, 4>;

struct HexMeshingOptions {
  /// Barycentric tolerance of the point location (grid units are O(1), tets much larger than it).
  double location_tolerance = 1e-9;
  /// Boundary padding: every boundary grid vertex gets an inner copy moved by `padding` grid units
  /// against each distinct normal of its boundary quads, the hexes touching the boundary use the
  /// copies, and one hex per boundary quad joins copy and original (a layer of boundary hexes, so
  /// no hex has two faces on the surface across a PolyCube edge). 0 = no padding. Not in the
  /// thesis; < 0.5 so a one-cell-thick part keeps a positive thickness. On by default since the
  /// map improvement and the hex smoothing (which moves the inner copies): measured on spot (same
  /// labelling) inverted hexes 2 -> 0, SJ min -0.034 -> 0.041, 1st percentile 0.18 -> 0.51.
  double padding = 0.3;
  /// Where run_polycube_volume locates each grid point g (the tet whose map sends it to the input).
  enum class Location {
    /// In the straight tets through the quantised vertices (quantize_polycube's V). Where the
    /// separable quantisation map bends inside a tet (a plane with different slopes on its two
    /// sides) a straight tet can invert or its surface triangle flip: the tets then overlap and
    /// the grid points there are located in the wrong ones (armadillo c = 4.5: 36 inverted hexes
    /// in one grid layer, session 9).
    quantised_tets,
    /// In the PolyCube tets at grid_to_polycube(g), the exact inverse of the quantisation (the
    /// second build_hex_mesh): inverted quantised tets no longer matter, but a plane gap much
    /// thinner than H becomes one layer of flat hexes, where the straight quantised tets smear it
    /// over the tets that straddle it (session 9, same maps: armadillo 36 -> 0 inverted hexes, but
    /// Hausdorff 2.22 -> 2.58%, spot 0.96 -> 1.10%, bimba SJ min 0.330 -> 0.226).
    exact_inverse,
    /// Through the exact inverse in the grid cells the straight quantised tets fold (cells met by
    /// the bounding box of an inverted or flat quantised tet or of a flipped quantised surface
    /// triangle, grown by `folded_region_rings` cells), in the straight quantised tets elsewhere.
    /// Both agree on every tet the quantisation maps affinely, so the two regions join without a
    /// seam except in tets that straddle a bent plane.
    exact_inverse_where_folded,
  };
  Location location = Location::quantised_tets;
  /// Cells around the folded ones also located through the exact inverse. 1: every hex whose cell
  /// meets a folded tet gets all 8 corners from the same (exact) location, since a corner g is
  /// located by the cell floor(g) and the corners of cell c have floors c .. c + (1, 1, 1).
  int folded_region_rings = 1;
  /// run_polycube_volume with `location` = quantised_tets: when the smoothed mesh still has
  /// inverted hexes and the quantised tets fold, mesh and smooth again with
  /// exact_inverse_where_folded and keep whichever has fewer inverted hexes (then the higher SJ
  /// minimum). Not the default location because on spot it costs SJ min 0.377 -> 0.333 and
  /// Hausdorff 0.93 -> 0.99% (session 10), while on the armadillo (c = 4.5) it removes all 36
  /// inverted hexes. Ours.
  bool retry_where_folded = true;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct HexMeshingResult {
  HexMesh hexes;              ///< on the input (VTK/MEDIT corner order, positively oriented when the map is)
  Eigen::MatrixX3d grid_V;    ///< the same vertices in the quantised PolyCube (grid units, integers)
  QuadMatrix boundary_quads;  ///< faces used by one hex, outward (right-hand rule)
  int n_unlocated_vertices = 0;  ///< grid vertices found in no tet (clamped to the nearest candidate)
};

/// `input_tets`: the tet mesh of the input (positions on the input); `quantized`: the same tets'
/// vertices in the quantised PolyCube (quantize_polycube's V); `n_surface_vertices`: the first
/// rows that are surface vertices.
/// @throws InvalidInputError on mismatched sizes or options; SolverError when no cell is inside.
HexMeshingResult build_hex_mesh(const TetMesh& input_tets, const Eigen::MatrixX3d& quantized, int n_surface_vertices,
                                const HexMeshingOptions& options = {});

/// The same, each grid point located as `options.location` says: quantised_tets as above
/// (quantization.V), exact_inverse in the PolyCube tets themselves (`polycube_positions`, rows as
/// input_tets.V) at grid_to_polycube(quantization, g), or exact_inverse_where_folded (the exact
/// inverse in the cells where quantization.V inverts a tet or quantization.flipped_triangles lie,
/// quantization.V elsewhere). Why the exact inverse: the separable map is not affine on a tet that
/// straddles a plane with different slopes on its two sides, so the straight quantised tet can
/// invert (bimba c = 4: 17 after untangling, armadillo more) and the grid points there are located
/// in the wrong tets; its inverse is affine on every grid cell, so the hexes inherit only the
/// volume map. The tets are binned by the bounding box of their quantised vertices' exact images,
/// which contains their exact image (the map is monotone per axis).
HexMeshingResult build_hex_mesh(const TetMesh& input_tets, const Eigen::MatrixX3d& polycube_positions,
                                const PolycubeQuantizationResult& quantization, int n_surface_vertices,
                                const HexMeshingOptions& options = {});

}  // namespace polyskel::polycut
