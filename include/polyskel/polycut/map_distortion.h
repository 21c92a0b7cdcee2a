// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Distortion of a piecewise-linear surface map (input -> PolyCube, same connectivity), as in
/// the thesis' Table 2.1 and Fig. 2.14. Per triangle, s1 >= s2 are the singular values of the
/// map's Jacobian (input -> PolyCube) after scaling the PolyCube to the input's total area:
///  - angle distortion [THCM04]: area-weighted mean of (s1/s2 + s2/s1) / 2;
///  - area distortion [THCM04]: area-weighted mean of (s1 s2 + 1/(s1 s2)) / 2;
///  - stretch [PH03]: the L2 stretch efficiency 1 / sqrt(sum A (1/s1^2 + 1/s2^2)/2 / sum A) of the
///    inverse map (PolyCube -> input), A the input triangle areas.
/// The optimum is 1 for all three (angles and stretch >= 1 resp. <= 1).
///
/// References:
///  - [THCM04] M. Tarini, K. Hormann, P. Cignoni, C. Montani, "PolyCube-Maps", SIGGRAPH 2004.
///  - [PH03] E. Praun, H. Hoppe, "Spherical parametrization and remeshing", SIGGRAPH 2003 (after
///    P. Sander et al., "Texture mapping progressive meshes", SIGGRAPH 2001, for L2 stretch).

#include "polyskel/core/types.h"

namespace polyskel::polycut {

struct MapDistortion {
  double angle = 1.0;
  double area = 1.0;
  double stretch = 1.0;
  int n_degenerate = 0;  ///< triangles of zero area on either side or flipped (excluded; counted)
};

/// Parameters of the foldover-free distortion energy that the map improvement minimises (V. Garanzha
/// et al., "Foldover-free maps in 50 lines of code", ACM TOG 40(4), 2021): per simplex, with J the
/// map's Jacobian and d the dimension, (1 - theta) tr(J^T J) / chi^(2/d) + theta (det J^2 + 1) / chi,
/// chi = (det J + sqrt(eps^2 + det J^2)) / 2, eps decreasing to ~0 as the map untangles
/// (surface_map.h, hex_smoothing.h).
struct MapEnergyOptions {
  double theta = 0.5;              ///< weight of the area/volume term against the shape term
  int max_outer_iterations = 40;   ///< eps updates
  int max_lbfgs_iterations = 200;  ///< L-BFGS iterations per eps
  int lbfgs_memory = 10;
  double relative_tolerance = 1e-5;  ///< energy change that ends the untangled iterations
  int max_untangled_iterations = 40;
  /// Stop when this many eps updates in a row did not lower the number of inverted simplices
  /// (those resting on fixed, folded vertices cannot be untangled).
  int stall_iterations = 10;
  /// > 0: once an eps update leaves more than `slow_progress_ratio` of the simplices inverted
  /// before it, only the vertices within this many rings of those still inverted move (the eps
  /// updates the last few need then cost a small part of the map each), then the whole map once
  /// more without the simplices still inverted (left to the caller's untangler). 0: the whole map
  /// until the stall or the cap. Ours (session 7: the bunny's volume map ran 40 eps updates over
  /// all 116K tets for its last 43 -> 4 inverted tets).
  int local_untangling_rings = 0;
  double slow_progress_ratio = 0.5;
};

/// `mapped`: positions of `surface`'s vertices under the map (same connectivity).
MapDistortion map_distortion(const TriMesh& surface, const Eigen::MatrixX3d& mapped);

}  // namespace polyskel::polycut
