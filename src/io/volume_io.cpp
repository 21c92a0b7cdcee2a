// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/io/volume_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

#include "io/detail/text_cursor.h"
#include "polyskel/core/atomic_file.h"

namespace polyskel::io {

namespace {

using RowMajorInts = std::vector<int>;

/// Lower-case copy, for MEDIT keywords whose capitalisation varies between writers.
std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

long read_count(detail::TextCursor& cursor, std::string_view section) {
  const long n = cursor.integer("entry count");
  if (n < 0) cursor.fail(fmt::format("negative entry count in section {}", section));
  return n;
}

/// Reads `n` entries of `arity` 1-based indices plus one reference each.
void read_elements(detail::TextCursor& cursor, std::string_view section, int arity, RowMajorInts& out) {
  const long n = read_count(cursor, section);
  out.reserve(static_cast<size_t>(std::min<long>(n, 1 << 24)) * arity);
  for (long i = 0; i < n; ++i) {
    if (cursor.at_end())
      cursor.fail(fmt::format("file ends after {} of {} {} (truncated?)", i, n, section));
    for (int k = 0; k < arity; ++k) {
      const long index = cursor.integer("vertex index");
      if (index < 1 || index > INT32_MAX) cursor.fail(fmt::format("{} index {} (indices start at 1)", section, index));
      out.push_back(static_cast<int>(index - 1));
    }
    (void)cursor.integer("reference");
  }
}

template <int Arity>
Eigen::Matrix<int, Eigen::Dynamic, Arity> to_matrix(const RowMajorInts& flat) {
  return Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, Arity, Arity == 1 ? Eigen::ColMajor : Eigen::RowMajor>>(
      flat.data(), static_cast<Eigen::Index>(flat.size() / Arity), Arity);
}

/// Skips a section we do not use: a count, then one entry per line.
void skip_section(detail::TextCursor& cursor, std::string_view section) {
  const long n = read_count(cursor, section);
  cursor.skip_line();
  for (long i = 0; i < n; ++i) {
    if (cursor.at_end()) cursor.fail(fmt::format("file ends inside section {} (truncated?)", section));
    cursor.skip_line();
  }
}

void check_indices(const std::string& path, std::string_view section, const RowMajorInts& flat, long n_vertices) {
  for (size_t i = 0; i < flat.size(); ++i)
    if (flat[i] >= n_vertices)
      throw IoError(path, fmt::format("{} reference vertex {} but the file has {} vertices", section,
                                      flat[i] + 1, n_vertices));
}

}  // namespace

VolumeMesh read_medit(const std::filesystem::path& path) {
  const std::string bytes = detail::read_file_bytes(path);
  const std::string name = path.string();
  detail::TextCursor cursor(bytes, name);
  if (cursor.at_end()) throw IoError(name, "empty file");
  std::vector<double> xyz;
  RowMajorInts triangles, quads, tets, hexes;
  bool has_version = false;
  while (!cursor.at_end()) {
    const std::string keyword = lower(cursor.token("section keyword"));
    if (keyword == "meshversionformatted") {
      const long version = cursor.integer("version");
      if (version < 1 || version > 2) cursor.fail(fmt::format("unsupported MEDIT version {}", version));
      has_version = true;
    } else if (keyword == "dimension") {
      if (cursor.integer("dimension") != 3) cursor.fail("only 3D MEDIT meshes are supported");
    } else if (keyword == "vertices") {
      const long n = read_count(cursor, "Vertices");
      xyz.reserve(3 * static_cast<size_t>(std::min<long>(n, static_cast<long>(bytes.size()))));
      for (long i = 0; i < n; ++i) {
        if (cursor.at_end()) cursor.fail(fmt::format("file ends after {} of {} Vertices (truncated?)", i, n));
        for (int k = 0; k < 3; ++k) xyz.push_back(cursor.real("vertex coordinate"));
        (void)cursor.integer("reference");
      }
    } else if (keyword == "triangles") {
      read_elements(cursor, "Triangles", 3, triangles);
    } else if (keyword == "quadrilaterals") {
      read_elements(cursor, "Quadrilaterals", 4, quads);
    } else if (keyword == "tetrahedra") {
      read_elements(cursor, "Tetrahedra", 4, tets);
    } else if (keyword == "hexahedra") {
      read_elements(cursor, "Hexahedra", 8, hexes);
    } else if (keyword == "end") {
      break;
    } else if (!keyword.empty() && std::isalpha(static_cast<unsigned char>(keyword[0]))) {
      skip_section(cursor, keyword);
    } else {
      cursor.fail("expected a MEDIT section keyword, found '" + detail::TextCursor::clip(keyword) + "'");
    }
  }
  if (!has_version) throw IoError(name, "not a MEDIT file: no MeshVersionFormatted");
  if (xyz.empty()) throw IoError(name, "no vertices in file");
  const long n_vertices = static_cast<long>(xyz.size() / 3);
  check_indices(name, "Triangles", triangles, n_vertices);
  check_indices(name, "Quadrilaterals", quads, n_vertices);
  check_indices(name, "Tetrahedra", tets, n_vertices);
  check_indices(name, "Hexahedra", hexes, n_vertices);
  VolumeMesh mesh;
  mesh.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(xyz.data(), n_vertices, 3);
  mesh.triangles = to_matrix<3>(triangles);
  mesh.quads = to_matrix<4>(quads);
  mesh.T = to_matrix<4>(tets);
  mesh.H = to_matrix<8>(hexes);
  return mesh;
}

TetMesh read_medit_tets(const std::filesystem::path& path) {
  VolumeMesh mesh = read_medit(path);
  if (mesh.T.rows() == 0) throw IoError(path.string(), "no Tetrahedra in file");
  return {std::move(mesh.V), std::move(mesh.T)};
}

HexMesh read_medit_hexes(const std::filesystem::path& path) {
  VolumeMesh mesh = read_medit(path);
  if (mesh.H.rows() == 0) throw IoError(path.string(), "no Hexahedra in file");
  return {std::move(mesh.V), std::move(mesh.H)};
}

namespace {

template <typename Cells>
void check_cells(const std::filesystem::path& path, const Eigen::MatrixX3d& V, const Cells& cells) {
  if (!V.allFinite()) throw InvalidInputError(path.string() + ": mesh has non-finite coordinates");
  if (cells.size() > 0 && (cells.minCoeff() < 0 || cells.maxCoeff() >= V.rows()))
    throw InvalidInputError(path.string() + ": cell indices out of range");
}

template <typename Cells>
void append_medit_section(std::string& buffer, const char* section, const Cells& cells) {
  if (cells.rows() == 0) return;
  auto out = std::back_inserter(buffer);
  fmt::format_to(out, "{}\n{}\n", section, cells.rows());
  for (Eigen::Index c = 0; c < cells.rows(); ++c) {
    for (Eigen::Index k = 0; k < cells.cols(); ++k) fmt::format_to(out, "{} ", cells(c, k) + 1);
    buffer += "0\n";
  }
}

std::string medit_vertices(const Eigen::MatrixX3d& V) {
  std::string buffer = fmt::format("MeshVersionFormatted 2\nDimension 3\nVertices\n{}\n", V.rows());
  auto out = std::back_inserter(buffer);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    fmt::format_to(out, "{:.17g} {:.17g} {:.17g} 0\n", V(v, 0), V(v, 1), V(v, 2));
  return buffer;
}

template <typename Cells>
void write_vtk_cells(const std::filesystem::path& path, const Eigen::MatrixX3d& V, const Cells& cells,
                     int cell_type, const std::vector<VtkCellField>& fields) {
  check_cells(path, V, cells);
  for (const auto& field : fields)
    if (field.values.size() != cells.rows() || field.name.empty() ||
        field.name.find_first_of(" \t\n") != std::string::npos)
      throw InvalidInputError(fmt::format("{}: cell field '{}' needs {} values and a name without spaces",
                                          path.string(), field.name, cells.rows()));
  std::string buffer = fmt::format(
      "# vtk DataFile Version 3.0\npolyskel volume mesh\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {} double\n",
      V.rows());
  auto out = std::back_inserter(buffer);
  for (Eigen::Index v = 0; v < V.rows(); ++v) fmt::format_to(out, "{:.17g} {:.17g} {:.17g}\n", V(v, 0), V(v, 1), V(v, 2));
  const auto n = cells.rows(), arity = cells.cols();
  fmt::format_to(out, "CELLS {} {}\n", n, n * (arity + 1));
  for (Eigen::Index c = 0; c < n; ++c) {
    fmt::format_to(out, "{}", arity);
    for (Eigen::Index k = 0; k < arity; ++k) fmt::format_to(out, " {}", cells(c, k));
    buffer += '\n';
  }
  fmt::format_to(out, "CELL_TYPES {}\n", n);
  for (Eigen::Index c = 0; c < n; ++c) fmt::format_to(out, "{}\n", cell_type);
  if (!fields.empty()) fmt::format_to(out, "CELL_DATA {}\n", n);
  for (const auto& field : fields) {
    fmt::format_to(out, "SCALARS {} double 1\nLOOKUP_TABLE default\n", field.name);
    for (Eigen::Index c = 0; c < n; ++c) fmt::format_to(out, "{:.17g}\n", field.values[c]);
  }
  write_text_atomically(path, buffer);
}

}  // namespace

void write_medit(const std::filesystem::path& path, const TetMesh& mesh, const Eigen::MatrixX3i& boundary_triangles) {
  check_cells(path, mesh.V, mesh.T);
  check_cells(path, mesh.V, boundary_triangles);
  std::string buffer = medit_vertices(mesh.V);
  append_medit_section(buffer, "Triangles", boundary_triangles);
  append_medit_section(buffer, "Tetrahedra", mesh.T);
  buffer += "End\n";
  write_text_atomically(path, buffer);
}

void write_medit(const std::filesystem::path& path, const HexMesh& mesh, const QuadMatrix& boundary_quads) {
  check_cells(path, mesh.V, mesh.H);
  check_cells(path, mesh.V, boundary_quads);
  std::string buffer = medit_vertices(mesh.V);
  append_medit_section(buffer, "Quadrilaterals", boundary_quads);
  append_medit_section(buffer, "Hexahedra", mesh.H);
  buffer += "End\n";
  write_text_atomically(path, buffer);
}

void write_vtk(const std::filesystem::path& path, const TetMesh& mesh, const std::vector<VtkCellField>& cell_fields) {
  write_vtk_cells(path, mesh.V, mesh.T, 10, cell_fields);
}

void write_vtk(const std::filesystem::path& path, const HexMesh& mesh, const std::vector<VtkCellField>& cell_fields) {
  write_vtk_cells(path, mesh.V, mesh.H, 12, cell_fields);
}

VolumeMesh read_vtk(const std::filesystem::path& path) {
  const std::string bytes = detail::read_file_bytes(path);
  const std::string name = path.string();
  detail::TextCursor cursor(bytes, name, '\0');
  if (cursor.at_end()) throw IoError(name, "empty file");
  if (cursor.token("header") != "#" || cursor.token_on_line() != "vtk")
    cursor.fail("not a legacy VTK file: first line must start with '# vtk'");
  cursor.skip_line();
  cursor.skip_line();  // title
  if (cursor.token("format") != "ASCII") cursor.fail("only ASCII VTK files are supported");
  if (cursor.token("DATASET") != "DATASET" || cursor.token_on_line() != "UNSTRUCTURED_GRID")
    cursor.fail("expected 'DATASET UNSTRUCTURED_GRID'");
  std::vector<double> xyz;
  std::vector<std::vector<int>> cells;
  RowMajorInts tets, hexes, triangles, quads;
  while (!cursor.at_end()) {
    const auto keyword = cursor.token("section");
    if (keyword == "POINTS") {
      const long n = read_count(cursor, "POINTS");
      cursor.skip_line();
      for (long i = 0; i < 3 * n; ++i) {
        if (cursor.at_end()) cursor.fail(fmt::format("file ends inside POINTS ({} expected, truncated?)", n));
        xyz.push_back(cursor.real("point coordinate"));
      }
    } else if (keyword == "CELLS") {
      const long n = read_count(cursor, "CELLS");
      (void)cursor.integer("CELLS size");
      for (long c = 0; c < n; ++c) {
        if (cursor.at_end()) cursor.fail(fmt::format("file ends inside CELLS ({} expected, truncated?)", n));
        const long arity = cursor.integer("cell size");
        if (arity < 1 || arity > 64) cursor.fail(fmt::format("cell with {} vertices", arity));
        std::vector<int> cell;
        for (long k = 0; k < arity; ++k) {
          const long index = cursor.integer("cell vertex index");
          if (index < 0 || index >= static_cast<long>(xyz.size() / 3))
            cursor.fail(fmt::format("cell index {} out of range [0, {})", index, xyz.size() / 3));
          cell.push_back(static_cast<int>(index));
        }
        cells.push_back(std::move(cell));
      }
    } else if (keyword == "CELL_TYPES") {
      const long n = read_count(cursor, "CELL_TYPES");
      if (n != static_cast<long>(cells.size())) cursor.fail("CELL_TYPES count differs from CELLS count");
      for (long c = 0; c < n; ++c) {
        const long type = cursor.integer("cell type");
        const auto& cell = cells[static_cast<size_t>(c)];
        const auto expect = [&](size_t arity, RowMajorInts& out) {
          if (cell.size() != arity) cursor.fail(fmt::format("cell type {} with {} vertices", type, cell.size()));
          out.insert(out.end(), cell.begin(), cell.end());
        };
        if (type == 10) expect(4, tets);
        else if (type == 12) expect(8, hexes);
        else if (type == 5) expect(3, triangles);
        else if (type == 9) expect(4, quads);
        else cursor.fail(fmt::format("unsupported VTK cell type {}", type));
      }
    } else if (keyword == "CELL_DATA" || keyword == "POINT_DATA") {
      break;
    } else {
      cursor.fail("unexpected VTK section '" + detail::TextCursor::clip(keyword) + "'");
    }
  }
  if (xyz.empty()) throw IoError(name, "no POINTS in file");
  VolumeMesh mesh;
  mesh.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      xyz.data(), static_cast<Eigen::Index>(xyz.size() / 3), 3);
  mesh.T = to_matrix<4>(tets);
  mesh.H = to_matrix<8>(hexes);
  mesh.triangles = to_matrix<3>(triangles);
  mesh.quads = to_matrix<4>(quads);
  return mesh;
}

}  // namespace polyskel::io
