// SPDX-License-Identifier: GPL-3.0-or-later
// Object File Format: 'OFF' (or COFF, NOFF, STOFF, NOFF_SK, ... : the extra per-vertex
// colours, normals or texture coordinates are skipped), counts on the header line or the
// next one, '#' comments, polygons fan-triangulated, per-face colours skipped.

#include <fmt/format.h>

#include <algorithm>

#include "io/detail/mesh_builder.h"
#include "io/detail/text_cursor.h"
#include "polyskel/io/read_mesh.h"

namespace polyskel::io {

namespace {

struct OffHeader {
  long n_vertices = 0;
  long n_faces = 0;
};

bool is_off_keyword(std::string_view token) { return token.find("OFF") != std::string_view::npos; }

OffHeader read_off_header(detail::TextCursor& cursor) {
  const std::string_view first = cursor.token("OFF header");
  OffHeader header;
  if (is_off_keyword(first)) {
    const auto prefix = first.substr(0, first.find("OFF"));
    if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos)
      cursor.fail("'" + std::string(first) + "': only 3D OFF is supported");
    if (cursor.line_has_more()) {
      const auto token = cursor.token_on_line();
      if (token == "BINARY") cursor.fail("binary OFF is not supported");
      header.n_vertices = cursor.to_integer(token, "vertex count");
    } else {
      header.n_vertices = cursor.integer("vertex count");
    }
  } else if (long n = 0; detail::parse_long(first, n)) {
    header.n_vertices = n;  // headerless OFF: the counts come first
  } else {
    cursor.fail("not an OFF file: expected 'OFF', found '" + detail::TextCursor::clip(first) + "'");
  }
  const auto faces = cursor.token_on_line();
  if (faces.empty()) cursor.fail("OFF header needs vertex and face counts");
  header.n_faces = cursor.to_integer(faces, "face count");
  if (header.n_vertices < 0 || header.n_faces < 0) cursor.fail("negative count in OFF header");
  cursor.skip_line();  // the edge count, if any, is not used
  return header;
}

}  // namespace

TriMesh read_off(const std::filesystem::path& path) {
  const std::string bytes = detail::read_file_bytes(path);
  detail::TextCursor cursor(bytes, path.string());
  if (cursor.at_end()) throw IoError(path.string(), "empty file");
  const OffHeader header = read_off_header(cursor);
  if (header.n_vertices == 0) throw IoError(path.string(), "no vertices in file");
  // Counts come from the file: bound the reservation by what the bytes can hold.
  const auto max_items = static_cast<long>(bytes.size() / 2);
  std::vector<double> xyz;
  xyz.reserve(3 * static_cast<size_t>(std::min(header.n_vertices, max_items)));
  for (long i = 0; i < header.n_vertices; ++i) {
    if (cursor.at_end())
      cursor.fail(fmt::format("file ends after {} of {} vertices (truncated?)", i, header.n_vertices));
    for (int k = 0; k < 3; ++k) xyz.push_back(cursor.real("vertex coordinate"));
    cursor.skip_line();
  }
  std::vector<int> triangles;
  triangles.reserve(3 * static_cast<size_t>(std::min(header.n_faces, max_items)));
  std::vector<int> polygon;
  for (long f = 0; f < header.n_faces; ++f) {
    if (cursor.at_end())
      cursor.fail(fmt::format("file ends after {} of {} faces (truncated?)", f, header.n_faces));
    const long n = cursor.integer("face vertex count");
    if (n < 3) cursor.fail(fmt::format("face with {} vertices (at least 3 needed)", n));
    polygon.clear();
    for (long k = 0; k < n; ++k) {
      const long index = cursor.integer("face vertex index");
      if (index < 0 || index >= header.n_vertices)
        cursor.fail(fmt::format("face index {} out of range [0, {})", index, header.n_vertices));
      polygon.push_back(static_cast<int>(index));
    }
    detail::append_fan(triangles, polygon.data(), polygon.size());
    cursor.skip_line();
  }
  return detail::make_mesh(xyz, triangles);
}

}  // namespace polyskel::io
