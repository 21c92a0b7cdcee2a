// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh writers. Text formats print coordinates with %.17g, which reads back bit-exactly;
// the body is formatted into one buffer and written through write_file_atomically.

#include "polyskel/io/write_mesh.h"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <iterator>

#include "io/detail/text_cursor.h"
#include "polyskel/core/atomic_file.h"
#include "polyskel/core/error.h"

namespace polyskel::io {

namespace {

void check_mesh(const std::filesystem::path& path, const TriMesh& mesh) {
  if (!mesh.V.allFinite()) throw InvalidInputError(path.string() + ": mesh has non-finite coordinates");
  if (mesh.n_faces() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.n_vertices()))
    throw InvalidInputError(path.string() + ": mesh has face indices out of range");
}

void write_buffer(const std::filesystem::path& path, const std::string& buffer, bool binary) {
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(buffer.data(), static_cast<std::streamsize>(buffer.size())); },
      binary);
}

template <typename T>
void append_le(std::string& buffer, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  buffer.append(bytes, sizeof(T));
}

void append_vertices(std::string& buffer, const TriMesh& mesh, const char* prefix) {
  auto out = std::back_inserter(buffer);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    fmt::format_to(out, "{}{:.17g} {:.17g} {:.17g}\n", prefix, mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
}

}  // namespace

void write_obj(const std::filesystem::path& path, const TriMesh& mesh) {
  check_mesh(path, mesh);
  std::string buffer = "# polyskel\n";
  buffer.reserve(static_cast<size_t>(mesh.n_vertices()) * 64 + static_cast<size_t>(mesh.n_faces()) * 24);
  append_vertices(buffer, mesh, "v ");
  auto out = std::back_inserter(buffer);
  for (int f = 0; f < mesh.n_faces(); ++f)
    fmt::format_to(out, "f {} {} {}\n", mesh.F(f, 0) + 1, mesh.F(f, 1) + 1, mesh.F(f, 2) + 1);
  write_buffer(path, buffer, false);
}

void write_off(const std::filesystem::path& path, const TriMesh& mesh) {
  check_mesh(path, mesh);
  std::string buffer = fmt::format("OFF\n{} {} 0\n", mesh.n_vertices(), mesh.n_faces());
  buffer.reserve(static_cast<size_t>(mesh.n_vertices()) * 64 + static_cast<size_t>(mesh.n_faces()) * 24);
  append_vertices(buffer, mesh, "");
  auto out = std::back_inserter(buffer);
  for (int f = 0; f < mesh.n_faces(); ++f)
    fmt::format_to(out, "3 {} {} {}\n", mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
  write_buffer(path, buffer, false);
}

void write_ply(const std::filesystem::path& path, const TriMesh& mesh,
               const std::optional<FaceColors>& face_colors, bool ascii) {
  check_mesh(path, mesh);
  if (face_colors && face_colors->rows() != mesh.F.rows())
    throw InvalidInputError(fmt::format("{}: {} face colours for {} faces", path.string(),
                                        face_colors->rows(), mesh.F.rows()));
  std::string buffer = fmt::format(
      "ply\nformat {} 1.0\ncomment written by polyskel\nelement vertex {}\n"
      "property double x\nproperty double y\nproperty double z\n"
      "element face {}\nproperty list uchar int vertex_indices\n",
      ascii ? "ascii" : "binary_little_endian", mesh.n_vertices(), mesh.n_faces());
  if (face_colors) buffer += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  buffer += "end_header\n";
  auto out = std::back_inserter(buffer);
  if (ascii) {
    append_vertices(buffer, mesh, "");
    for (int f = 0; f < mesh.n_faces(); ++f) {
      fmt::format_to(out, "3 {} {} {}", mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
      if (face_colors)
        fmt::format_to(out, " {} {} {}", (*face_colors)(f, 0), (*face_colors)(f, 1), (*face_colors)(f, 2));
      buffer += '\n';
    }
  } else {
    buffer.reserve(buffer.size() + static_cast<size_t>(mesh.n_vertices()) * 24 +
                   static_cast<size_t>(mesh.n_faces()) * 16);
    for (int v = 0; v < mesh.n_vertices(); ++v)
      for (int k = 0; k < 3; ++k) append_le(buffer, mesh.V(v, k));
    for (int f = 0; f < mesh.n_faces(); ++f) {
      append_le(buffer, std::uint8_t{3});
      for (int k = 0; k < 3; ++k) append_le(buffer, std::int32_t{mesh.F(f, k)});
      if (face_colors)
        for (int k = 0; k < 3; ++k) append_le(buffer, std::uint8_t{(*face_colors)(f, k)});
    }
  }
  write_buffer(path, buffer, !ascii);
}

void write_stl(const std::filesystem::path& path, const TriMesh& mesh) {
  check_mesh(path, mesh);
  if (mesh.n_faces() == 0) throw InvalidInputError(path.string() + ": STL cannot store a point set");
  std::string buffer(80, '\0');
  std::memcpy(buffer.data(), "binary STL written by polyskel", 30);
  append_le(buffer, static_cast<std::uint32_t>(mesh.n_faces()));
  buffer.reserve(84 + 50 * static_cast<size_t>(mesh.n_faces()));
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
    const Vec3 normal = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) append_le(buffer, std::isfinite(normal[k]) ? static_cast<float>(normal[k]) : 0.0f);
    for (const Vec3* p : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) append_le(buffer, static_cast<float>((*p)[k]));
    append_le(buffer, std::uint16_t{0});
  }
  write_buffer(path, buffer, true);
}

void write_mesh(const std::filesystem::path& path, const TriMesh& mesh) {
  const std::string extension = detail::lower_extension(path);
  if (extension == ".obj") return write_obj(path, mesh);
  if (extension == ".off") return write_off(path, mesh);
  if (extension == ".ply") return write_ply(path, mesh);
  if (extension == ".stl") return write_stl(path, mesh);
  throw IoError(path.string(), "cannot write format '" + extension + "' (expected .obj, .off, .ply or .stl)");
}

}  // namespace polyskel::io
