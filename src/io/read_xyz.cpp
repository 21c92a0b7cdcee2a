// SPDX-License-Identifier: GPL-3.0-or-later
// XYZ point sets: one point per line, 'x y z' optionally followed by a normal 'nx ny nz'
// (ignored), '#' comments. A first line holding a single integer is a point count (the
// cloudcontr variant) and is checked against the points that follow.

#include <fmt/format.h>

#include <optional>

#include "io/detail/mesh_builder.h"
#include "io/detail/text_cursor.h"
#include "polyskel/io/read_mesh.h"

namespace polyskel::io {

TriMesh read_xyz(const std::filesystem::path& path) {
  const std::string bytes = detail::read_file_bytes(path);
  detail::TextCursor cursor(bytes, path.string());
  if (cursor.at_end()) throw IoError(path.string(), "empty file");
  std::vector<double> xyz;
  xyz.reserve(bytes.size() / 12);
  std::optional<long> declared_count;
  {
    detail::TextCursor probe = cursor;
    long count = 0;
    if (detail::parse_long(probe.token_on_line(), count) && !probe.line_has_more()) {
      if (count < 0) cursor.fail("negative point count");
      declared_count = count;
      cursor.skip_line();
    }
  }
  while (!cursor.at_end()) {
    int n_values = 0;
    for (auto token = cursor.token_on_line(); !token.empty(); token = cursor.token_on_line(), ++n_values) {
      if (n_values < 3)
        xyz.push_back(cursor.to_real(token, "point coordinate"));
      else
        (void)cursor.to_real(token, "normal component");
    }
    if (n_values != 3 && n_values != 6)
      cursor.fail(fmt::format("expected 'x y z' or 'x y z nx ny nz', found {} values", n_values));
    cursor.skip_line();
  }
  if (declared_count && *declared_count != static_cast<long>(xyz.size() / 3))
    cursor.fail(fmt::format("the first line declares {} points, the file has {} (truncated?)",
                            *declared_count, xyz.size() / 3));
  return detail::make_mesh(xyz, {});
}

}  // namespace polyskel::io
