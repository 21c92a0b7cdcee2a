// SPDX-License-Identifier: GPL-3.0-or-later
// Wavefront OBJ: 'v' positions and 'f' polygons; texture/normal references (a/b/c, a//c)
// and every other statement are ignored, negative indices count back from the last vertex.

#include <fmt/format.h>

#include <array>
#include <string_view>

#include "io/detail/mesh_builder.h"
#include "io/detail/text_cursor.h"
#include "polyskel/io/read_mesh.h"

namespace polyskel::io {

namespace {

// Statements that carry nothing for a triangle mesh; anything else is an error, so that a
// file that is not OBJ at all does not read as an empty mesh.
bool is_ignored_statement(std::string_view keyword) {
  static constexpr std::array<std::string_view, 30> kIgnored = {
      "vt",     "vn",       "vp",       "g",       "o",     "s",      "usemtl", "mtllib",
      "l",      "p",        "cstype",   "deg",     "bmat",  "step",   "curv",   "curv2",
      "surf",   "parm",     "trim",     "hole",    "scrv",  "sp",     "end",    "con",
      "mg",     "lod",      "bevel",    "usemap",  "maplib", "shadow_obj"};
  for (const auto ignored : kIgnored)
    if (keyword == ignored) return true;
  return keyword == "trace_obj" || keyword == "c_interp" || keyword == "d_interp" ||
         keyword == "ctech" || keyword == "stech";
}

int obj_index(detail::TextCursor& cursor, std::string_view token, long n_vertices) {
  const auto slash = token.find('/');
  const auto number = token.substr(0, slash);
  const long index = cursor.to_integer(number, "face vertex index");
  if (index == 0) cursor.fail("face index 0 (OBJ indices start at 1)");
  const long resolved = index > 0 ? index - 1 : n_vertices + index;
  if (resolved < 0 || resolved >= n_vertices)
    cursor.fail(fmt::format("face index {} out of range ({} vertices defined so far)", index,
                            n_vertices));
  return static_cast<int>(resolved);
}

}  // namespace

TriMesh read_obj(const std::filesystem::path& path) {
  const std::string bytes = detail::read_file_bytes(path);
  detail::TextCursor cursor(bytes, path.string());
  if (cursor.at_end()) throw IoError(path.string(), "empty file");
  std::vector<double> xyz;
  std::vector<int> triangles;
  std::vector<int> polygon;
  xyz.reserve(bytes.size() / 16);
  triangles.reserve(bytes.size() / 8);
  while (!cursor.at_end()) {
    const std::string_view keyword = cursor.token("statement");
    if (keyword == "v") {
      for (int k = 0; k < 3; ++k) {
        const auto token = cursor.token_on_line();
        if (token.empty()) cursor.fail("vertex needs 3 coordinates");
        xyz.push_back(cursor.to_real(token, "vertex coordinate"));
      }
    } else if (keyword == "f") {
      polygon.clear();
      const auto n_vertices = static_cast<long>(xyz.size() / 3);
      for (auto token = cursor.token_on_line(); !token.empty(); token = cursor.token_on_line())
        polygon.push_back(obj_index(cursor, token, n_vertices));
      if (polygon.size() < 3)
        cursor.fail(fmt::format("face with {} vertices (at least 3 needed)", polygon.size()));
      detail::append_fan(triangles, polygon.data(), polygon.size());
    } else if (!is_ignored_statement(keyword)) {
      cursor.fail("unknown OBJ statement '" + detail::TextCursor::clip(keyword) + "'");
    }
    cursor.skip_line();
  }
  if (xyz.empty()) throw IoError(path.string(), "no vertices in file");
  return detail::make_mesh(xyz, triangles);
}

}  // namespace polyskel::io
