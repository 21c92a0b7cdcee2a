// SPDX-License-Identifier: GPL-3.0-or-later
// XYZ point sets: one point per line, 'x y z' optionally followed by a normal 'nx ny nz'
// (ignored), '#' comments.

#include <fmt/format.h>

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
  return detail::make_mesh(xyz, {});
}

}  // namespace polyskel::io
