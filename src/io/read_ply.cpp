// SPDX-License-Identifier: GPL-3.0-or-later
// Stanford PLY: ascii, binary_little_endian and binary_big_endian bodies with any elements
// and properties. Only vertex x/y/z and the face list 'vertex_indices' (or 'vertex_index')
// are kept; every other element or property is read and dropped. No face element: points.

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "io/detail/mesh_builder.h"
#include "io/detail/text_cursor.h"
#include "polyskel/io/read_mesh.h"

namespace polyskel::io {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  long count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  ///< first byte after the 'end_header' line
  long body_line = 0;      ///< its line number (ascii bodies)
};

std::optional<PlyType> parse_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::Int8;
  if (name == "uchar" || name == "uint8") return PlyType::UInt8;
  if (name == "short" || name == "int16") return PlyType::Int16;
  if (name == "ushort" || name == "uint16") return PlyType::UInt16;
  if (name == "int" || name == "int32") return PlyType::Int32;
  if (name == "uint" || name == "uint32") return PlyType::UInt32;
  if (name == "float" || name == "float32") return PlyType::Float32;
  if (name == "double" || name == "float64") return PlyType::Float64;
  return std::nullopt;
}

bool is_integer_type(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

PlyType require_type(detail::TextCursor& cursor, std::string_view name) {
  const auto type = parse_type(name);
  if (!type) cursor.fail("unknown PLY property type '" + detail::TextCursor::clip(name) + "'");
  return *type;
}

void read_property_line(detail::TextCursor& cursor, PlyHeader& header) {
  if (header.elements.empty()) cursor.fail("'property' before any 'element'");
  PlyProperty property;
  const auto first = cursor.token_on_line();
  if (first == "list") {
    property.is_list = true;
    property.count_type = require_type(cursor, cursor.token_on_line());
    if (!is_integer_type(property.count_type)) cursor.fail("PLY list count must be an integer type");
    property.type = require_type(cursor, cursor.token_on_line());
  } else {
    property.type = require_type(cursor, first);
  }
  const auto name = cursor.token_on_line();
  if (name.empty()) cursor.fail("PLY property without a name");
  property.name = std::string(name);
  header.elements.back().properties.push_back(std::move(property));
}

PlyHeader read_ply_header(const std::string& bytes, const std::string& path) {
  detail::TextCursor cursor(bytes, path, '\0');
  if (cursor.at_end()) throw IoError(path, "empty file");
  if (cursor.token("'ply'") != "ply") cursor.fail("not a PLY file: first line must be 'ply'");
  cursor.skip_line();
  PlyHeader header;
  bool has_format = false;
  while (true) {
    if (cursor.at_end()) cursor.fail("file ends inside the PLY header (no 'end_header')");
    const auto keyword = cursor.token("header keyword");
    if (keyword == "end_header") {
      header.body_line = cursor.line() + 1;
      cursor.skip_line();
      break;
    }
    if (keyword == "format") {
      const auto format = cursor.token_on_line();
      if (format == "ascii") header.format = PlyFormat::Ascii;
      else if (format == "binary_little_endian") header.format = PlyFormat::BinaryLittleEndian;
      else if (format == "binary_big_endian") header.format = PlyFormat::BinaryBigEndian;
      else cursor.fail("unknown PLY format '" + detail::TextCursor::clip(format) + "'");
      has_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(cursor.token_on_line());
      const auto count = cursor.token_on_line();
      if (element.name.empty() || count.empty()) cursor.fail("PLY element needs a name and a count");
      element.count = cursor.to_integer(count, "element count");
      if (element.count < 0) cursor.fail("negative PLY element count");
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      read_property_line(cursor, header);
    } else if (keyword != "comment" && keyword != "obj_info") {
      cursor.fail("unknown PLY header keyword '" + detail::TextCursor::clip(keyword) + "'");
    }
    cursor.skip_line();
  }
  if (!has_format) throw IoError(path, "PLY header has no 'format' line");
  header.body_offset = cursor.position();
  return header;
}

/// Where the properties the mesh needs sit inside the vertex and face elements.
struct PlyLayout {
  int vertex_element = -1, face_element = -1;
  int x = -1, y = -1, z = -1;
  int indices = -1;
  int red = -1, green = -1, blue = -1;  ///< face colour properties, if any
  [[nodiscard]] bool has_colors() const { return red >= 0 && green >= 0 && blue >= 0; }
};

PlyLayout find_layout(const PlyHeader& header, const std::string& path) {
  PlyLayout layout;
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    const auto& element = header.elements[e];
    if (element.name == "vertex") layout.vertex_element = e;
    if (element.name == "face") layout.face_element = e;
    for (int p = 0; p < static_cast<int>(element.properties.size()); ++p) {
      const auto& property = element.properties[p];
      if (element.name == "vertex" && !property.is_list) {
        if (property.name == "x") layout.x = p;
        if (property.name == "y") layout.y = p;
        if (property.name == "z") layout.z = p;
      }
      if (element.name == "face" && !property.is_list) {
        if (property.name == "red") layout.red = p;
        if (property.name == "green") layout.green = p;
        if (property.name == "blue") layout.blue = p;
      }
      if (element.name == "face" && property.is_list &&
          (property.name == "vertex_indices" || property.name == "vertex_index"))
        layout.indices = p;
    }
  }
  if (layout.vertex_element < 0) throw IoError(path, "PLY file has no 'vertex' element");
  if (layout.x < 0 || layout.y < 0 || layout.z < 0)
    throw IoError(path, "PLY vertex element lacks x, y or z");
  if (layout.face_element >= 0 && layout.indices < 0 && header.elements[layout.face_element].count > 0)
    throw IoError(path, "PLY face element has no 'vertex_indices' list");
  return layout;
}

/// Collects vertices and triangles while the body is walked element by element.
struct PlySink {
  const PlyLayout& layout;
  const std::string& path;
  long n_vertices = 0;
  std::vector<double> xyz;
  std::vector<int> triangles;
  std::vector<int> polygon;
  std::vector<unsigned char> colors;  ///< rgb per triangle
  double color[3] = {0, 0, 0};        ///< of the face being read
  bool float_colors = false;

  /// Remembers property `p` of the face element when it is a colour channel.
  void face_value(int p, double value) {
    const int channel = p == layout.red ? 0 : p == layout.green ? 1 : p == layout.blue ? 2 : -1;
    if (channel >= 0) color[channel] = value;
  }

  void add_polygon(long face, long line) {
    if (polygon.size() < 3) fail(fmt::format("face {} has {} vertices (at least 3 needed)", face, polygon.size()), line);
    for (const int v : polygon)
      if (v < 0 || v >= n_vertices)
        fail(fmt::format("face {} index {} out of range [0, {})", face, v, n_vertices), line);
    detail::append_fan(triangles, polygon.data(), polygon.size());
    if (!layout.has_colors()) return;
    for (size_t t = 0; t + 2 < polygon.size(); ++t)
      for (const double c : color) {
        const double scaled = float_colors ? c * 255.0 : c;
        colors.push_back(static_cast<unsigned char>(std::clamp(std::lround(scaled), 0L, 255L)));
      }
  }
  [[noreturn]] void fail(const std::string& message, long line) const {
    if (line > 0) throw IoError(path, message, line);
    throw IoError(path, message);
  }
};

/// A property the mesh does not use: must be a number, may be anything finite or not.
void skip_ascii_value(detail::TextCursor& cursor) {
  const auto token = cursor.token("property value");
  double value = 0.0;
  bool finite = true;
  if (!detail::parse_double(token, value, finite))
    cursor.fail("expected a number, found '" + detail::TextCursor::clip(token) + "'");
}

void read_ascii_body(const std::string& bytes, const PlyHeader& header, PlySink& sink) {
  detail::TextCursor cursor(std::string_view(bytes).substr(header.body_offset), sink.path, '\0',
                            header.body_line);
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    const auto& element = header.elements[e];
    for (long i = 0; i < element.count; ++i) {
      if (cursor.at_end())
        cursor.fail(fmt::format("file ends after {} of {} '{}' elements (truncated?)", i,
                                element.count, element.name));
      sink.polygon.clear();
      for (int p = 0; p < static_cast<int>(element.properties.size()); ++p) {
        const auto& property = element.properties[p];
        if (property.is_list) {
          const long n = cursor.integer("list count");
          if (n < 0) cursor.fail("negative list count");
          const bool keep = e == sink.layout.face_element && p == sink.layout.indices;
          for (long k = 0; k < n; ++k) {
            if (keep) {
              const long v = cursor.integer("face vertex index");
              sink.polygon.push_back(v < 0 || v > INT32_MAX ? -1 : static_cast<int>(v));
            } else {
              skip_ascii_value(cursor);
            }
          }
        } else if (e == sink.layout.vertex_element &&
                   (p == sink.layout.x || p == sink.layout.y || p == sink.layout.z)) {
          sink.xyz.push_back(cursor.real("vertex coordinate"));
        } else if (e == sink.layout.face_element) {
          sink.face_value(p, cursor.real("face property"));
        } else {
          skip_ascii_value(cursor);
        }
      }
      if (e == sink.layout.vertex_element) ++sink.n_vertices;
      if (e == sink.layout.face_element) sink.add_polygon(i, cursor.line());
    }
  }
}

double read_binary_value(detail::BinaryCursor& cursor, PlyType type) {
  switch (type) {
    case PlyType::Int8: return cursor.read<std::int8_t>("PLY data");
    case PlyType::UInt8: return cursor.read<std::uint8_t>("PLY data");
    case PlyType::Int16: return cursor.read<std::int16_t>("PLY data");
    case PlyType::UInt16: return cursor.read<std::uint16_t>("PLY data");
    case PlyType::Int32: return cursor.read<std::int32_t>("PLY data");
    case PlyType::UInt32: return cursor.read<std::uint32_t>("PLY data");
    case PlyType::Float32: return cursor.read<float>("PLY data");
    case PlyType::Float64: return cursor.read<double>("PLY data");
  }
  return 0.0;
}

void read_binary_body(const std::string& bytes, const PlyHeader& header, PlySink& sink) {
  detail::BinaryCursor cursor(bytes, header.body_offset, sink.path,
                              header.format == PlyFormat::BinaryBigEndian);
  for (int e = 0; e < static_cast<int>(header.elements.size()); ++e) {
    const auto& element = header.elements[e];
    for (long i = 0; i < element.count; ++i) {
      if (cursor.remaining() == 0)
        sink.fail(fmt::format("truncated binary PLY: file ends after {} of {} '{}' elements", i,
                              element.count, element.name), 0);
      sink.polygon.clear();
      for (int p = 0; p < static_cast<int>(element.properties.size()); ++p) {
        const auto& property = element.properties[p];
        if (property.is_list) {
          const double n = read_binary_value(cursor, property.count_type);
          if (n < 0) sink.fail(fmt::format("negative list count in '{}' {}", element.name, i), 0);
          const bool keep = e == sink.layout.face_element && p == sink.layout.indices;
          for (long k = 0; k < static_cast<long>(n); ++k) {
            const double value = read_binary_value(cursor, property.type);
            if (keep) sink.polygon.push_back(value < 0 || value > INT32_MAX ? -1 : static_cast<int>(value));
          }
        } else {
          const double value = read_binary_value(cursor, property.type);
          if (e == sink.layout.vertex_element &&
              (p == sink.layout.x || p == sink.layout.y || p == sink.layout.z)) {
            if (!std::isfinite(value))
              sink.fail(fmt::format("non-finite coordinate in vertex {}", i), 0);
            sink.xyz.push_back(value);
          } else if (e == sink.layout.face_element) {
            sink.face_value(p, value);
          }
        }
      }
      if (e == sink.layout.vertex_element) ++sink.n_vertices;
      if (e == sink.layout.face_element) sink.add_polygon(i, 0);
    }
  }
}

/// Values were appended in declaration order; reorder each triple to x, y, z.
void reorder_coordinates(std::vector<double>& xyz, const PlyLayout& layout) {
  int order[3] = {layout.x, layout.y, layout.z};  // property index of x, y, z
  int rank[3];                                    // position of x, y, z in each stored triple
  for (int a = 0; a < 3; ++a) {
    rank[a] = 0;
    for (int b = 0; b < 3; ++b)
      if (order[b] < order[a]) ++rank[a];
  }
  if (rank[0] == 0 && rank[1] == 1 && rank[2] == 2) return;
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const double stored[3] = {xyz[i], xyz[i + 1], xyz[i + 2]};
    for (int a = 0; a < 3; ++a) xyz[i + a] = stored[rank[a]];
  }
}

}  // namespace

TriMesh read_ply(const std::filesystem::path& path) {
  std::optional<FaceColors> ignored;
  return read_ply(path, ignored);
}

TriMesh read_ply(const std::filesystem::path& path, std::optional<FaceColors>& face_colors) {
  face_colors.reset();
  const std::string bytes = detail::read_file_bytes(path);
  const std::string name = path.string();
  PlyHeader header = read_ply_header(bytes, name);
  const PlyLayout layout = find_layout(header, name);
  PlySink sink{layout, name, 0, {}, {}, {}, {}, {0, 0, 0}, false};
  if (layout.has_colors()) {
    const auto& properties = header.elements[layout.face_element].properties;
    sink.float_colors = !is_integer_type(properties[layout.red].type);
  }
  const long n_vertices = header.elements[layout.vertex_element].count;
  sink.xyz.reserve(3 * static_cast<size_t>(std::min<long>(n_vertices, static_cast<long>(bytes.size()))));
  // Faces index vertices: the vertex element must come first for the range checks.
  if (layout.face_element >= 0 && layout.face_element < layout.vertex_element)
    throw IoError(name, "PLY face element comes before the vertex element");
  if (header.format == PlyFormat::Ascii)
    read_ascii_body(bytes, header, sink);
  else
    read_binary_body(bytes, header, sink);
  if (sink.n_vertices == 0) throw IoError(name, "no vertices in file");
  reorder_coordinates(sink.xyz, layout);
  if (layout.has_colors())
    face_colors = Eigen::Map<const Eigen::Matrix<unsigned char, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        sink.colors.data(), static_cast<Eigen::Index>(sink.colors.size() / 3), 3);
  return detail::make_mesh(sink.xyz, sink.triangles);
}

}  // namespace polyskel::io
