// SPDX-License-Identifier: GPL-3.0-or-later
// STL, ascii or binary. STL stores each triangle with its own three corners; corners with
// exactly the same coordinates are welded into one vertex, numbered in order of first
// occurrence, so the result has the connectivity the file's author meant.

#include <fmt/format.h>

#include <array>
#include <bit>
#include <unordered_map>

#include "io/detail/mesh_builder.h"
#include "io/detail/text_cursor.h"
#include "polyskel/io/read_mesh.h"

namespace polyskel::io {

namespace {

constexpr size_t kBinaryHeaderBytes = 84;
constexpr size_t kBinaryTriangleBytes = 50;

using PointKey = std::array<std::uint64_t, 3>;

struct PointKeyHash {
  size_t operator()(const PointKey& key) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (const auto word : key) h = (h ^ word) * 0xff51afd7ed558ccdULL, h ^= h >> 32;
    return static_cast<size_t>(h);
  }
};

/// Welds exactly coincident points (+0 and -0 count as the same point).
class Welder {
 public:
  explicit Welder(size_t expected_corners) { index_.reserve(expected_corners / 4 + 16); }

  void add_corner(double x, double y, double z) {
    const PointKey key = {bits(x), bits(y), bits(z)};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(xyz_.size() / 3));
    if (inserted) xyz_.insert(xyz_.end(), {x, y, z});
    triangles_.push_back(it->second);
  }

  [[nodiscard]] size_t n_corners() const { return triangles_.size(); }
  [[nodiscard]] TriMesh mesh() const { return detail::make_mesh(xyz_, triangles_); }

 private:
  static std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value == 0.0 ? 0.0 : value); }

  std::unordered_map<PointKey, int, PointKeyHash> index_;
  std::vector<double> xyz_;
  std::vector<int> triangles_;
};

TriMesh read_binary_stl(const std::string& bytes, const std::string& path, std::uint32_t n_triangles) {
  detail::BinaryCursor cursor(bytes, kBinaryHeaderBytes, path, /*big_endian=*/false);
  Welder welder(3 * static_cast<size_t>(n_triangles));
  for (std::uint32_t t = 0; t < n_triangles; ++t) {
    for (int k = 0; k < 3; ++k) (void)cursor.read<float>("facet normal");
    for (int corner = 0; corner < 3; ++corner) {
      const double x = cursor.read<float>("vertex"), y = cursor.read<float>("vertex"),
                   z = cursor.read<float>("vertex");
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw IoError(path, fmt::format("non-finite coordinate in triangle {}", t));
      welder.add_corner(x, y, z);
    }
    (void)cursor.read<std::uint16_t>("attribute");
  }
  return welder.mesh();
}

TriMesh read_ascii_stl(const std::string& bytes, const std::string& path) {
  detail::TextCursor cursor(bytes, path, '\0');
  Welder welder(bytes.size() / 40);
  if (cursor.token("'solid'") != "solid") cursor.fail("not an STL file: expected 'solid'");
  cursor.skip_line();
  int corners_in_loop = -1;  // -1: outside 'outer loop'
  bool ended = false;
  while (!cursor.at_end()) {
    const auto keyword = cursor.token("STL keyword");
    if (keyword == "facet" || keyword == "endfacet" || keyword == "endsolid" || keyword == "solid") {
      if (corners_in_loop >= 0) cursor.fail("'" + std::string(keyword) + "' inside a loop");
      ended = keyword == "endsolid";
      cursor.skip_line();  // normal or solid name
    } else if (keyword == "outer") {
      if (cursor.token_on_line() != "loop") cursor.fail("expected 'outer loop'");
      corners_in_loop = 0;
    } else if (keyword == "vertex") {
      if (corners_in_loop < 0) cursor.fail("'vertex' outside 'outer loop'");
      if (++corners_in_loop > 3) cursor.fail("facet with more than 3 vertices");
      const double x = cursor.real("vertex coordinate"), y = cursor.real("vertex coordinate"),
                   z = cursor.real("vertex coordinate");
      welder.add_corner(x, y, z);
    } else if (keyword == "endloop") {
      if (corners_in_loop != 3)
        cursor.fail(fmt::format("facet with {} vertices (3 needed)", std::max(corners_in_loop, 0)));
      corners_in_loop = -1;
    } else {
      cursor.fail("unexpected token '" + detail::TextCursor::clip(keyword) + "' in ascii STL");
    }
  }
  if (corners_in_loop >= 0 || (!ended && welder.n_corners() > 0))
    cursor.fail("file ends inside a facet or before 'endsolid' (truncated?)");
  if (welder.n_corners() == 0) throw IoError(path, "no triangles in STL file");
  return welder.mesh();
}

bool starts_with_solid(const std::string& bytes) {
  size_t i = 0;
  while (i < bytes.size() && detail::is_blank(bytes[i])) ++i;
  return bytes.compare(i, 5, "solid") == 0;
}

}  // namespace

TriMesh read_stl(const std::filesystem::path& path) {
  const std::string bytes = detail::read_file_bytes(path);
  const std::string name = path.string();
  if (bytes.empty()) throw IoError(name, "empty file");
  // Binary when the size matches the triangle count exactly: binary headers may also begin
  // with "solid", so the size is the reliable test.
  std::uint32_t n_triangles = 0;
  if (bytes.size() >= kBinaryHeaderBytes) {
    std::memcpy(&n_triangles, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n_triangles = __builtin_bswap32(n_triangles);
    if (bytes.size() == kBinaryHeaderBytes + kBinaryTriangleBytes * static_cast<size_t>(n_triangles)) {
      if (n_triangles == 0) throw IoError(name, "binary STL with no triangles");
      return read_binary_stl(bytes, name, n_triangles);
    }
  }
  if (starts_with_solid(bytes)) return read_ascii_stl(bytes, name);
  if (bytes.size() < kBinaryHeaderBytes)
    throw IoError(name, fmt::format("truncated binary STL: {} bytes, the header alone needs 84", bytes.size()));
  throw IoError(name, fmt::format("truncated or corrupt binary STL: header promises {} triangles "
                                  "({} bytes), file has {} bytes",
                                  n_triangles, kBinaryHeaderBytes + kBinaryTriangleBytes * size_t{n_triangles},
                                  bytes.size()));
}

}  // namespace polyskel::io
