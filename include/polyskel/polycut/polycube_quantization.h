// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Quantisation of an exact PolyCube onto the integer grid (thesis §2.5, "the corners of the
/// PolyCube need to be placed at vertices of a fixed size grid"): in units of the hex size H, every
/// PolyCube plane gets an integer coordinate, so every corner lands on a grid vertex and the
/// PolyCube becomes a union of unit cubes (the hexes of hex_meshing.h).
///
/// References:
///  - Thesis (Livesu), §2.5 "Positioning and parameterization", quantisation paragraph.
///
/// Deviation: the thesis relocates the non-corner vertices with mean-value coordinates of their
/// PolyCube face [HF06] and the interior with 3D mean-value coordinates of the surface cage
/// [JSW05]. Here every vertex (surface and interior) is moved by one separable map
/// (x, y, z) -> (f_x(x), f_y(y), f_z(z)), f_a piecewise linear and strictly increasing through
/// (plane coordinate, integer) for the planes of axis a. It moves corners and planes exactly like
/// the thesis' relocation, is a bijection of space (so the quantised PolyCube stays embedded and
/// two distinct planes never merge: a PolyCube edge never degenerates), and costs O(#vertices).
/// Tets it inverts (rare: only those straddling a plane with very different slopes on its two
/// sides) are untangled by moving interior vertices (detail/tet_untangling.h).

#include <array>
#include <vector>

#include "polyskel/polycut/polycube_positioning.h"

namespace polyskel::polycut {

struct PolycubeQuantizationOptions {
  /// Edge length H of a hex in the PolyCube's (input) units; 0 = chosen so that the hex mesh has
  /// about `target_hex_count` hexes (issue 3: "about 10K-20K hexes"). Not in the thesis.
  double hex_size = 0.0;
  /// Hex count aimed at when hex_size == 0 (iterated: the count is the quantised volume).
  int target_hex_count = 15000;
  /// Untangling sweeps for tets the quantisation inverts (interior vertices only).
  int max_untangle_sweeps = 200;
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct PolycubeQuantizationResult {
  Eigen::MatrixX3d V;    ///< all tet vertices in grid units: plane vertices exactly on integers
  double hex_size = 0.0; ///< H: one grid unit in the PolyCube's units
  /// Per axis, the distinct plane coordinates (sorted) and their integer coordinates.
  std::array<std::vector<double>, 3> plane_coordinates;
  std::array<std::vector<int>, 3> grid_coordinates;
  int n_hexes = 0;  ///< cells inside the quantised PolyCube (its volume in grid units)
  int n_planes_shifted = 0;  ///< planes whose rounded coordinate was moved to keep them apart
  int n_inverted_tets_before_untangling = 0;
  int n_inverted_tets = 0;
  int n_flipped_faces = 0;  ///< surface triangles no longer facing their label direction
  /// Those triangles (vertex indices into V): where the straight quantised tets fold over the
  /// surface (HexMeshingOptions::Location::exact_inverse_where_folded).
  Eigen::MatrixX3i flipped_triangles;
};

/// The inverse of the quantisation's separable map at a point g in grid units: per axis, the
/// piecewise-linear f_a^-1 through (integer, plane coordinate), exactly the plane coordinate at a
/// plane's integer. Between two consecutive integers of an axis f_a^-1 is affine, so on every grid
/// cell the inverse is one affine map (a cell never straddles a plane).
Vec3 grid_to_polycube(const PolycubeQuantizationResult& quantized, const Vec3& g);
/// The separable map itself (PolyCube coordinates -> grid units), as applied to the vertices
/// before the untangling of PolycubeQuantizationResult::V.
Vec3 polycube_to_grid(const PolycubeQuantizationResult& quantized, const Vec3& p);

/// Quantises the PolyCube `polycube` (tets at PolyCube positions, the first `surface.F`-indexed
/// rows on its surface) whose planes are `planes`.
/// @throws InvalidInputError on bad options or when the PolyCube has no volume.
PolycubeQuantizationResult quantize_polycube(const TetMesh& polycube, const Eigen::MatrixX3i& F,
                                             const Labeling& labeling, const std::vector<PolycubePlane>& planes,
                                             const PolycubeQuantizationOptions& options = {});

}  // namespace polyskel::polycut
