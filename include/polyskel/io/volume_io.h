// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Volume meshes: MEDIT `.mesh` (read and write; the format of TetGen, Gmsh, cinolib and
/// the PolyCube/hex-meshing literature) and legacy ASCII VTK unstructured grids (write, and
/// read back what we write; for ParaView). Indices are 0-based in memory; MEDIT files are
/// 1-based. Hexahedra use the VTK/MEDIT vertex order documented on HexMesh.

#include <filesystem>
#include <string>
#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::io {

using QuadMatrix = Eigen::Matrix<int, Eigen::Dynamic, 4>;

/// Everything polyskel reads from a volume file. Sections the file lacks stay empty.
struct VolumeMesh {
  Eigen::MatrixX3d V;
  Eigen::Matrix<int, Eigen::Dynamic, 4> T;  ///< tetrahedra
  Eigen::Matrix<int, Eigen::Dynamic, 8> H;  ///< hexahedra
  Eigen::MatrixX3i triangles;               ///< boundary (or any) triangles
  QuadMatrix quads;                         ///< boundary (or any) quadrilaterals
};

/// A per-cell scalar field written to VTK CELL_DATA (e.g. the scaled Jacobian of each hex).
struct VtkCellField {
  std::string name;        ///< no spaces
  Eigen::VectorXd values;  ///< one per cell
};

/// Reads MEDIT ascii `.mesh`: Vertices, Triangles, Quadrilaterals, Tetrahedra, Hexahedra;
/// other sections (Edges, Corners, Normals, ...) are skipped by their entry count.
/// @throws IoError naming file and line on malformed or truncated input.
VolumeMesh read_medit(const std::filesystem::path& path);
/// read_medit, requiring tetrahedra. @throws IoError when the file has none.
TetMesh read_medit_tets(const std::filesystem::path& path);
/// read_medit, requiring hexahedra. @throws IoError when the file has none.
HexMesh read_medit_hexes(const std::filesystem::path& path);

/// Writes MEDIT `.mesh` (MeshVersionFormatted 2, Dimension 3, %.17g coordinates), atomically,
/// with the optional boundary as a Triangles (tets) or Quadrilaterals (hexes) section.
void write_medit(const std::filesystem::path& path, const TetMesh& mesh,
                 const Eigen::MatrixX3i& boundary_triangles = {});
void write_medit(const std::filesystem::path& path, const HexMesh& mesh,
                 const QuadMatrix& boundary_quads = {});

/// Writes a legacy ASCII VTK unstructured grid (cell type 10 = tetra, 12 = hexahedron).
void write_vtk(const std::filesystem::path& path, const TetMesh& mesh,
               const std::vector<VtkCellField>& cell_fields = {});
void write_vtk(const std::filesystem::path& path, const HexMesh& mesh,
               const std::vector<VtkCellField>& cell_fields = {});

/// Reads a legacy ASCII VTK unstructured grid with tetra, hexahedron, triangle and quad
/// cells (POINT_DATA / CELL_DATA are ignored). @throws IoError
VolumeMesh read_vtk(const std::filesystem::path& path);

}  // namespace polyskel::io
