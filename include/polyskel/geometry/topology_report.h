// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// What a user needs to know about a mesh before running an algorithm on it.

#include <string>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::geometry {

struct MeshAdjacency;

struct TopologyReport {
  int n_vertices = 0;
  int n_faces = 0;
  int n_edges = 0;
  int n_border_edges = 0;            ///< edges with one incident face
  int n_nonmanifold_edges = 0;       ///< edges with more than two incident faces
  int n_nonmanifold_vertices = 0;    ///< vertices whose faces form more than one fan
  int n_isolated_vertices = 0;       ///< vertices used by no face
  int n_degenerate_faces = 0;        ///< zero area or repeated vertex index
  int n_duplicate_vertices = 0;      ///< vertices at exactly the position of an earlier one
  int n_inconsistent_edges = 0;      ///< manifold edges traversed twice in the same direction
  int n_components = 0;              ///< connected components (through shared vertices)
  int euler_characteristic = 0;      ///< V - E + F over the used vertices
  bool closed = false;               ///< no border edge
  bool edge_manifold = false;
  bool vertex_manifold = false;
  bool oriented = false;             ///< consistently oriented
  /// Sum of the genera of the components; meaningful only for closed manifold meshes.
  int genus = 0;
  BoundingBox bounding_box;
  double signed_volume = 0.0;        ///< > 0 when a closed mesh is oriented outwards

  /// True when the mesh is a closed, oriented 2-manifold without degenerate faces.
  [[nodiscard]] bool is_closed_manifold() const {
    return closed && edge_manifold && vertex_manifold && oriented;
  }
  /// One line naming the first reason the mesh is not a closed oriented manifold, or "".
  [[nodiscard]] std::string first_defect() const;
};

TopologyReport compute_topology_report(const TriMesh& mesh);
TopologyReport compute_topology_report(const TriMesh& mesh, const MeshAdjacency& adjacency);

}  // namespace polyskel::geometry
