// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Refinement of the labelled surface before the volume stages (issue 3, the coarse CAD
/// tessellations): every edge longer than a length derived from the hex size is split at its
/// midpoint, longest first, and the two halves of a triangle keep its label. The geometry does not
/// change (each new vertex lies on an input edge, each new triangle inside an input triangle), so
/// the hex boundary is still measured against the input itself.
///
/// Why: the surface map and the volume map (surface_map.h) are piecewise linear on the input's
/// triangles and tets. A PolyCube face carried by a handful of long triangles (a CAD box face
/// tessellated by two triangles, a cylinder by one strip) has no interior vertex that could move,
/// so the map cannot spread the distortion: it folds or squeezes the hexes there (inverted tets and
/// hexes, or hex boundaries 1-14% away on the nightmare models). With no edge longer than one hex
/// the maps have at least the hex mesh's resolution. The tet size follows (tet_meshing.h derives it
/// from the mean surface edge).
///
/// Not in the thesis (its inputs are fine meshes). Longest-edge bisection (Rivara 1984): an edge is
/// split only when it is the longest of both its triangles, which never creates a smaller angle
/// than half of the triangle's smallest one and always terminates.

#include "polyskel/core/types.h"
#include "polyskel/polycut/labeling.h"
#include "polyskel/polycut/polycube_quantization.h"

namespace polyskel::polycut {

struct SurfaceRefinementOptions {
  /// Longest edge kept, in hex sizes H: edges longer than max_edge_in_hexes * H are split; 0 = no
  /// refinement (the default until the whole model set has been re-run with it, see
  /// docs/polycut_volume.md, session 10). 1 would make no input triangle wider than one hex (the
  /// piecewise-linear maps as fine as the hex grid they are sampled at); 2 (measured) keeps the
  /// tet count at a few times the hex count. Ours, not in the thesis.
  double max_edge_in_hexes = 0.0;
  [[nodiscard]] bool enabled() const { return max_edge_in_hexes > 0.0; }
  /// @throws InvalidInputError naming the field.
  void validate() const;
};

struct SurfaceRefinementStats {
  int n_split_edges = 0;
  double max_edge_length = 0.0;  ///< the length the edges were split down to (input units)
};

/// The hex edge length the quantisation will use, before there is a PolyCube: options.hex_size when
/// set, else (volume / target_hex_count)^(1/3) from the surface's enclosed volume (the
/// quantisation's own relation, hex count = PolyCube volume / H^3; the PolyCube keeps the input's
/// size, Eq. 2.4). Returns 0 when the surface encloses no volume.
double estimate_hex_size(const TriMesh& surface, const PolycubeQuantizationOptions& options);

/// Splits every edge longer than `max_edge_length` at its midpoint, longest first (an edge only
/// once it is the longest of both its triangles), until none is left. New vertices are appended,
/// every triangle keeps its index and gives its label to the new one cut off it.
/// Returns the number of edges split. @pre surface edge-manifold; labeling one label per triangle.
/// @throws InvalidInputError when the labelling has the wrong size or max_edge_length <= 0.
int split_long_edges(TriMesh& surface, Labeling& labeling, double max_edge_length);

/// The stage: split_long_edges down to options.max_edge_in_hexes x estimate_hex_size(...); nothing
/// when options.max_edge_in_hexes is 0.
SurfaceRefinementStats refine_surface_for_hex_size(TriMesh& surface, Labeling& labeling,
                                                   const PolycubeQuantizationOptions& quantization,
                                                   const SurfaceRefinementOptions& options = {});

}  // namespace polyskel::polycut
