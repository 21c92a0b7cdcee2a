// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Untangling and smoothing of the PolyCube hex mesh (hex_meshing.h): the interior hex vertices
/// minimise the foldover-free energy (map_distortion.h, MapEnergyOptions) of the eight corner
/// tets of every hex — corner c and its three edge neighbours, whose determinant is the corner
/// Jacobian of the scaled Jacobian — against the corner of a cube of the mean hex size. The
/// boundary vertices stay where the map put them, on the input surface.
///
/// References:
///  - V. Garanzha et al., "Foldover-free maps in 50 lines of code", ACM TOG 40(4), 2021 (energy).
///  - P. Knupp, "Achieving finite element mesh quality via optimization of the Jacobian matrix
///    norm and associated quantities", IJNME 48, 2000 (hex quality through its corner tets).
///
/// Deviation: not in the thesis (§2.5 meshes the map as computed); common practice for PolyCube
/// hex meshes since Gregson et al. 2011.

#include "polyskel/polycut/hex_meshing.h"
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
};

struct HexSmoothingStats {
  int n_inverted_corners_before = 0;  ///< corner tets with determinant <= 0
  int n_inverted_corners_after = 0;
  int n_free_vertices = 0;
};

/// Moves the vertices of `hexes` that are on no quad of `boundary_quads`, near poor hexes.
HexSmoothingStats smooth_hex_mesh(HexMesh& hexes, const QuadMatrix& boundary_quads, const HexSmoothingOptions& options = {});

}  // namespace polyskel::polycut
