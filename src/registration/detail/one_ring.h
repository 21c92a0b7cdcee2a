// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Vertex one-rings and border flags straight from F, without the edge sort of
/// geometry::build_adjacency (which dominates the time budget on 166K-vertex poses).

#include <array>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::registration::detail {

struct OneRings {
  std::vector<int> offsets;     ///< row v is neighbours[offsets[v] .. offsets[v+1])
  std::vector<int> neighbours;  ///< distinct neighbours of each vertex, ascending
  std::vector<int> face_offsets;///< row v is faces[face_offsets[v] .. face_offsets[v+1])
  std::vector<int> faces;       ///< incident faces of each vertex, ascending
  std::vector<char> on_border;  ///< 1 when an incident edge has exactly one face
  /// mesh.F row by row: the passes over incident faces read one cache line per face instead
  /// of three columns of the column-major F.
  std::vector<std::array<int, 3>> triangles;

  [[nodiscard]] int n_vertices() const { return static_cast<int>(offsets.size()) - 1; }
};

/// @throws InvalidInputError when an index of F is out of range.
OneRings build_one_rings(const TriMesh& mesh);

}  // namespace polyskel::registration::detail
