// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// What a picture of a volume mesh shows: its boundary (faces used by one cell only) as
/// triangles, each remembering its cell and its polygon (a hex boundary quad is two
/// triangles of one polygon), and the per-hex scaled Jacobian used to colour it.
///
/// Scaled Jacobian of a hexahedron (Knupp, "Achieving finite element mesh quality via
/// optimization of the Jacobian matrix norm and associated quantities", IJNME 2000; the
/// definition of the Verdict library): at each of the 8 corners, the determinant of the three
/// unit edge vectors leaving it, taken in the right-handed order of the VTK/MEDIT numbering;
/// the hex's value is the minimum over its corners. 1 for a cube, <= 0 for an inverted corner.

#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::render {

/// Scaled Jacobian of every hex (#H values in [-1, 1]). A corner with a zero-length edge
/// counts as 0 (degenerate). @throws InvalidInputError for indices out of range.
Eigen::VectorXd hex_scaled_jacobians(const HexMesh& mesh);

/// Boundary of a volume mesh as a triangle mesh.
struct VolumeBoundary {
  TriMesh surface;            ///< boundary triangles, oriented outwards; vertices are the volume's
  std::vector<int> cell;      ///< per triangle: the cell it bounds
  std::vector<int> polygon;   ///< per triangle: its boundary polygon (quad or triangle) index
};

/// Boundary quads of a hex mesh (each split into two triangles of one polygon).
/// @throws InvalidInputError for indices out of range.
VolumeBoundary hex_boundary(const HexMesh& mesh);

/// Boundary triangles of a tet mesh. @throws InvalidInputError for indices out of range.
VolumeBoundary tet_boundary(const TetMesh& mesh);

}  // namespace polyskel::render
