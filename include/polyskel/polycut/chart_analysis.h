// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The structure a labelling induces on a mesh: charts, boundaries, corners, and the
/// PolyCube validity criteria of thesis §2.3 (after Eppstein & Mumford [EM10]).
///
/// Definitions (identical to ../shared/tools/polycube_check.py, so our verdicts and the
/// independent checker's agree):
/// - chart: connected set of same-label triangles, connected through shared edges;
/// - boundary edge: an edge whose two triangles lie in different charts;
/// - corner: a vertex touching three or more charts; its valence is its number of boundary
///   edges, which must be exactly 3;
/// - boundary: a maximal chain of boundary edges between the same two charts, split at
///   corners and at vertices with other than two boundary edges; a chain without such a
///   vertex is a loop;
/// - valid: no two charts with opposite labels share an edge or a vertex, every chart has at
///   least four edge-neighbours, every corner has valence 3.

#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/geometry/mesh_adjacency.h"
#include "polyskel/polycut/labeling.h"

namespace polyskel::polycut {

struct ChartBoundary {
  int chart_a = -1, chart_b = -1;  ///< chart_a < chart_b
  std::vector<int> vertices;       ///< chain of vertices (a loop repeats its first vertex last)
  std::vector<int> edges;          ///< mesh edges, edges[i] joins vertices[i], vertices[i+1]
  bool loop = false;
  /// The axis the boundary maps to (the third axis of its two labels), -1 for opposite labels.
  int axis = -1;
};

struct ChartAnalysis {
  Eigen::VectorXi chart_of_face;            ///< #F chart index
  std::vector<int> chart_label;             ///< per chart
  std::vector<std::vector<int>> chart_faces;
  std::vector<std::vector<int>> chart_neighbours;  ///< edge-adjacent charts, ascending
  std::vector<ChartBoundary> boundaries;
  std::vector<std::vector<int>> chart_boundaries;  ///< boundary indices per chart
  std::vector<int> corners;                 ///< corner vertices, ascending
  std::vector<int> boundary_valence;        ///< #V boundary edges per vertex

  // The validity criteria, as counts (all zero = valid).
  int n_opposite_edge_adjacencies = 0;      ///< chart pairs with opposite labels sharing an edge
  int n_opposite_vertex_adjacencies = 0;    ///< ... sharing only vertices
  int n_charts_with_few_neighbours = 0;     ///< charts with fewer than 4 neighbours
  int n_corners_bad_valence = 0;            ///< corners of valence != 3

  [[nodiscard]] int n_charts() const { return static_cast<int>(chart_label.size()); }
  [[nodiscard]] bool valid() const {
    return n_opposite_edge_adjacencies == 0 && n_opposite_vertex_adjacencies == 0 &&
           n_charts_with_few_neighbours == 0 && n_corners_bad_valence == 0;
  }
  /// Charts that touch vertex v (through its faces), ascending: vertex_charts.row(v).
  geometry::CompressedRows vertex_charts;
};

/// Boundaries that must map to a PolyCube edge of zero length: an open boundary (between two
/// corners) whose two end corners both touch one chart labelled along the boundary's axis, so
/// both ends lie on that chart's plane. Not one of the local criteria of §2.3 (nor of the
/// independent checker), but no PolyCube realises such a labelling: the faces on either side
/// of the edge cannot be embedded (fertility_FE_20k, session 5). Returns their indices.
std::vector<int> zero_length_boundaries(const ChartAnalysis& analysis);

/// Analyses `labels` on `mesh`. @pre mesh is edge-manifold; labels in [0, 6).
ChartAnalysis analyze_charts(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                             const Labeling& labels);

}  // namespace polyskel::polycut
