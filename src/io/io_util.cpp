// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <memory>

#include "io/detail/mesh_builder.h"
#include "io/detail/text_cursor.h"

namespace polyskel::io::detail {

std::string read_file_bytes(const std::filesystem::path& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) throw IoError(path.string(), "file not found");
  if (std::filesystem::is_directory(status)) throw IoError(path.string(), "is a folder, not a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw IoError(path.string(), "cannot open file for reading");
  std::string bytes;
  char chunk[1 << 16];
  size_t n = 0;
  const auto size = std::filesystem::file_size(path, error);
  if (!error) bytes.reserve(size);
  while ((n = std::fread(chunk, 1, sizeof(chunk), file.get())) > 0) bytes.append(chunk, n);
  if (std::ferror(file.get())) throw IoError(path.string(), "read error");
  return bytes;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

bool parse_double(std::string_view token, double& value, bool& finite) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value, std::chars_format::general);
  if (result.ptr != end) return false;
  if (result.ec == std::errc::result_out_of_range) {
    finite = false;
    return true;
  }
  if (result.ec != std::errc()) return false;
  finite = std::isfinite(value);
  return true;
}

bool parse_long(std::string_view token, long& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

TriMesh make_mesh(const std::vector<double>& xyz, const std::vector<int>& triangles) {
  TriMesh mesh;
  const auto n_vertices = static_cast<Eigen::Index>(xyz.size() / 3);
  const auto n_faces = static_cast<Eigen::Index>(triangles.size() / 3);
  mesh.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(xyz.data(),
                                                                                        n_vertices, 3);
  mesh.F = Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(triangles.data(),
                                                                                     n_faces, 3);
  return mesh;
}

}  // namespace polyskel::io::detail
