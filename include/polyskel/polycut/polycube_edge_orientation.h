// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Orientation of the PolyCube edges: for every PolyCube edge (a chart boundary between two
/// corners, along the axis neither of its charts is normal to), which of its two end planes comes
/// first along that axis. The positioning (§2.5) needs it to order the planes; the hard solve of
/// Eq. 2.4 alone leaves small faces mirrored.
///
/// Why a global check: the orientation read locally on the soft-planar solution (which side of the
/// edge each chart lies on) is wrong where that solution is folded, and then a PolyCube face
/// polygon can come out with a turning number no simple polygon has (bimba at c = 4: a 12-corner
/// -Z face and an 8-corner +X face turned by 0 instead of 360 degrees, so no embedding of their
/// charts exists and the map keeps its flips). Walking the boundary of an embedded planar face
/// with the face on the left turns by 4 quarter turns per outer loop and -4 per hole, 4 x its
/// Euler characteristic in all; at a valence-3 corner of an orthogonal polyhedron at most one of
/// the three faces has a reflex (270 degree) angle. The orientation flips, as cheaply as it can,
/// the order of plane pairs until every face and corner satisfies both. Not in the thesis (the
/// PolyCube literature checks the same turning condition on labellings, e.g. Eppstein & Mumford
/// 2010 for the corner types).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "polyskel/core/types.h"
#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut {

/// Nodes the exact orientation search may visit by default (a few seconds at worst; the
/// shared models are decided within 6K).
inline constexpr long kExactOrientationNodeBudget = 2'000'000;

/// One PolyCube edge: a chart boundary chain from corner to corner.
struct PolycubeEdge {
  std::array<int, 2> charts{};  ///< the two charts (numbered as PolycubePositioningResult::chart_label)
  std::vector<int> vertices;    ///< corner, ..., corner
  int axis = 0;                 ///< the axis the edge runs along
  /// Planes (PolycubePositioningResult::planes numbering) of its first and last corner along
  /// `axis`; equal planes make a zero-length edge.
  int first_plane = -1, last_plane = -1;
};

/// The PolyCube edges of a labelling, in a deterministic order.
/// @throws InvalidInputError as analyse_polycube_charts (wrong size, opposite labels on a vertex).
std::vector<PolycubeEdge> polycube_edges(const TriMesh& surface, const Labeling& labeling);

struct PolycubeEdgeOrientation {
  /// Per edge (polycube_edges order): +1 when its last plane must be above its first along its
  /// axis, -1 below, 0 for a zero-length edge (first_plane == last_plane).
  std::vector<int> sign;
  /// Per chart: quarter turns of its face polygon under `sign`, and the value of an embedded
  /// face (4 x the chart's Euler characteristic). Charts with a boundary loop without corners
  /// or a zero-length edge count as satisfied (nothing to orient; the latter cannot be embedded
  /// at all, a defect of the labelling).
  std::vector<int> face_turning, face_expected_turning;
  int n_bad_faces_before = 0;    ///< faces whose turning was wrong under the preferred signs
  int n_bad_faces = 0;           ///< ... left after the repair
  int n_bad_corners_before = 0;  ///< corners with more than one reflex face angle, before
  int n_bad_corners = 0;         ///< ... after
  int n_pairs_flipped = 0;       ///< plane pairs whose order the repair reversed
  /// Set when the greedy flips leave a defect and the exact search (branch and bound over every
  /// pair order) proves that no orientation satisfies all faces and corners: the labelling is
  /// valid by the criteria of §2.3 yet no PolyCube realises it (fertility_libigl at c = 3).
  bool proven_unrealisable = false;
  bool exact_search_out_of_budget = false;  ///< the exact search ran but could not decide
  std::vector<int> bad_faces;  ///< charts whose turning is still wrong, ascending
  /// Surface vertices where a labelling search should work on what is left wrong: the corners
  /// whose turns move each wrong face's turning number away from the embedded value (its
  /// reflex turns when it turns too little, its convex ones when too much, and any reversal),
  /// and the corners with two reflex angles. Ascending; empty when every face embeds.
  std::vector<int> defect_sites;
  /// One triangle of each chart whose face polygon turns exactly backwards (-4 x its Euler
  /// characteristic: the walk of its mirror image), ascending: the label of its opposite side
  /// would embed it.
  std::vector<int> mirrored_face_triangles;
};

/// Whether some orientation of a labelling's PolyCube edges turns every face as an embedded face
/// with at most one reflex angle per corner (orient_polycube_edges without preferences).
/// @return realisable true / false; `unknown` when the exact search ran out of its node budget.
struct PolycubeRealisability {
  bool realisable = false;
  bool unknown = false;
  int n_bad_faces = 0;    ///< faces left wrong by the best orientation found
  int n_bad_corners = 0;  ///< corners left with two reflex angles
  std::vector<int> defect_sites;  ///< as PolycubeEdgeOrientation::defect_sites
  std::vector<int> mirrored_face_triangles;  ///< as PolycubeEdgeOrientation::mirrored_face_triangles
};
PolycubeRealisability polycube_realisability(const TriMesh& surface, const Labeling& labeling,
                                             long exact_node_budget = kExactOrientationNodeBudget);

/// Orients the edges: per plane pair, the length-weighted vote of `preferred_sign` (per edge, 0 =
/// no preference) over the edges between those planes, else the order of `plane_coordinates`;
/// then, while some face has the wrong turning number or some corner two reflex angles, the
/// plane-pair flip that repairs most, cheapest first (cost: how far `plane_coordinates` must move);
/// if that leaves a defect, the cheapest orientation without one by branch and bound, if any
/// within `exact_node_budget` nodes.
/// @pre `edges` == polycube_edges(surface, labeling), preferred_sign.size() == edges.size().
PolycubeEdgeOrientation orient_polycube_edges(const TriMesh& surface, const Labeling& labeling,
                                              const std::vector<PolycubeEdge>& edges,
                                              const std::vector<int>& preferred_sign,
                                              const Eigen::VectorXd& plane_coordinates,
                                              long exact_node_budget = kExactOrientationNodeBudget);

/// Turning numbers of the face polygons of a PolyCube whose surface vertices are `V` (rows of
/// `surface`'s vertices; edge directions read from its corners), as in PolycubeEdgeOrientation.
std::vector<std::array<int, 2>> polycube_face_turnings(const TriMesh& surface, const Labeling& labeling,
                                                       const Eigen::MatrixX3d& V);

}  // namespace polyskel::polycut
