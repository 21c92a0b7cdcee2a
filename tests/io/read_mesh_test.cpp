// SPDX-License-Identifier: GPL-3.0-or-later
// Readers: every supported variant of every format, and every way a file can be malformed.

#include "polyskel/io/read_mesh.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>

#include "io/io_test_util.h"

namespace polyskel::io {
namespace {

using test::expect_io_error;
using test::ScratchDir;

Eigen::MatrixX3i faces(std::initializer_list<std::array<int, 3>> rows) {
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(rows.size()), 3);
  int r = 0;
  for (const auto& row : rows) F.row(r++) << row[0], row[1], row[2];
  return F;
}

// ---------------------------------------------------------------- OBJ

TEST(ReadObj, ReadsSlashIndicesNegativeIndicesAndIgnoresOtherStatements) {
  ScratchDir dir;
  const auto path = dir.write("square.obj",
                              "# a unit square, two ways\nmtllib m.mtl\no square\ng group\n"
                              "v 0 0 0\nv 1 0 0 1.0\nv 1 1 0\r\nv 0 1 0 0.5 0.5 0.5\n"
                              "vt 0 0\nvn 0 0 1\nusemtl red\ns off\n"
                              "f 1/1/1 2/2/1 3//1  # comment after a face\n"
                              "f -4 -2 -1\n");
  const TriMesh mesh = read_obj(path);
  ASSERT_EQ(mesh.n_vertices(), 4);
  EXPECT_EQ(mesh.V.row(1), Eigen::RowVector3d(1, 0, 0));
  EXPECT_EQ(mesh.F, faces({{0, 1, 2}, {0, 2, 3}}));
}

TEST(ReadObj, FanTriangulatesPolygons) {
  ScratchDir dir;
  const auto path = dir.write("pentagon.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n");
  EXPECT_EQ(read_obj(path).F, faces({{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
}

TEST(ReadObj, VerticesOnlyIsAPointSet) {
  ScratchDir dir;
  const TriMesh mesh = read_obj(dir.write("points.obj", "v 0 0 0\nv 1 2 3\n"));
  EXPECT_EQ(mesh.n_vertices(), 2);
  EXPECT_EQ(mesh.n_faces(), 0);
}

TEST(ReadObj, MalformedFilesNameFileAndLine) {
  ScratchDir dir;
  const auto check = [&](const std::string& name, const std::string& text, const std::string& fragment,
                         std::optional<long> line) {
    const auto path = dir.write(name, text);
    expect_io_error([&] { (void)read_obj(path); }, path, fragment, line);
  };
  check("empty.obj", "", "empty file", std::nullopt);
  check("blank.obj", "\n  \n# only a comment\n", "empty file", std::nullopt);
  check("garbage.obj", "v 0 0 0\nv 1 abc 0\n", "abc", 2);
  check("words.obj", "hello world\n", "unknown OBJ statement", 1);
  check("short_vertex.obj", "v 0 0\n", "3 coordinates", 1);
  check("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "non-finite", 3);
  check("inf.obj", "v 0 0 0\nv 1 0 inf\n", "non-finite", 2);
  check("overflow.obj", "v 0 0 0\nv 1 0 1e999\n", "non-finite", 2);
  check("zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index 0", 4);
  check("out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n", "out of range", 5);
  check("negative_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "out of range", 4);
  check("two_vertex_face.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "at least 3", 3);
  check("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n", "'x'", 4);
  check("no_vertices.obj", "o nothing\ng here\n", "no vertices", std::nullopt);
}

// ---------------------------------------------------------------- OFF

TEST(ReadOff, HeaderVariantsCommentsAndExtraColumns) {
  ScratchDir dir;
  const std::string body = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  for (const std::string header : {"OFF\n4 1 0\n", "OFF 4 1 0\n", "OFF\n# comment\n\n4 1\n", "4 1 0\n"}) {
    const TriMesh mesh = read_off(dir.write("quad.off", header + body));
    EXPECT_EQ(mesh.n_vertices(), 4) << header;
    EXPECT_EQ(mesh.F, faces({{0, 1, 2}, {0, 2, 3}})) << header;
  }
  const TriMesh coloured = read_off(dir.write(
      "coff.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2 10 20 30\n"));
  EXPECT_EQ(coloured.V.row(2), Eigen::RowVector3d(0, 1, 0));
  EXPECT_EQ(coloured.F, faces({{0, 1, 2}}));
  const TriMesh with_normals = read_off(dir.write("noff.off", "NOFF\n2 0\n1 2 3 0 0 1\n4 5 6 0 1 0\n"));
  EXPECT_EQ(with_normals.n_vertices(), 2);
  EXPECT_EQ(with_normals.V.row(1), Eigen::RowVector3d(4, 5, 6));
  EXPECT_EQ(with_normals.n_faces(), 0);
}

TEST(ReadOff, MalformedFilesNameFileAndLine) {
  ScratchDir dir;
  const auto check = [&](const std::string& name, const std::string& text, const std::string& fragment,
                         std::optional<long> line) {
    const auto path = dir.write(name, text);
    expect_io_error([&] { (void)read_off(path); }, path, fragment, line);
  };
  check("empty.off", "", "empty file", std::nullopt);
  check("garbage.off", "this is not a mesh\n", "not an OFF file", 1);
  check("no_counts.off", "OFF\n4\n", "counts", 2);
  check("truncated_vertices.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", "2 of 4 vertices", 4);
  check("truncated_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "1 of 2 faces", 6);
  check("truncated_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "end of file", 6);
  check("garbage_coordinate.off", "OFF\n3 1 0\n0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n", "zz", 4);
  check("nan.off", "OFF\n3 1 0\n0 0 0\n1 0 0\nNaN 1 0\n3 0 1 2\n", "non-finite", 5);
  check("out_of_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range", 6);
  check("negative_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "out of range", 6);
  check("two_vertex_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "at least 3", 6);
  check("no_vertices.off", "OFF\n0 0 0\n", "no vertices", std::nullopt);
  check("four_d.off", "4OFF\n1 0 0\n0 0 0 0\n", "3D", 1);
}

// ---------------------------------------------------------------- PLY

const std::string kAsciiPly =
    "ply\nformat ascii 1.0\ncomment two triangles of a square, with extras\n"
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
    "property uchar red\n"
    "element face 1\nproperty list uint int vertex_index\nproperty float quality\n"
    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    "0 0 0 1 255\n1 0 0 1 255\n1 1 0 1 255\n0 1 0.5 1 255\n4 0 1 2 3 0.5\n0 1\n";

TEST(ReadPly, AsciiWithExtraPropertiesAndElements) {
  ScratchDir dir;
  const TriMesh mesh = read_ply(dir.write("square.ply", kAsciiPly));
  ASSERT_EQ(mesh.n_vertices(), 4);
  EXPECT_EQ(mesh.V.row(3), Eigen::RowVector3d(0, 1, 0.5));
  EXPECT_EQ(mesh.F, faces({{0, 1, 2}, {0, 2, 3}}));
}

TEST(ReadPly, CoordinatesInAnyDeclarationOrder) {
  ScratchDir dir;
  const TriMesh mesh = read_ply(dir.write(
      "zyx.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double z\nproperty double w\n"
                 "property double x\nproperty double y\nend_header\n3 9 1 2\n"));
  EXPECT_EQ(mesh.V.row(0), Eigen::RowVector3d(1, 2, 3));
}

TEST(ReadPly, WithoutFacesIsAPointSet) {
  ScratchDir dir;
  const TriMesh mesh = read_ply(dir.write(
      "points.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n1 2 3\n4 5 6\n"));
  EXPECT_EQ(mesh.n_vertices(), 2);
  EXPECT_EQ(mesh.n_faces(), 0);
}

/// A binary PLY with float32 x y z (plus an unused double) and an int32-count uint32 list,
/// in the requested byte order, assembled byte by byte.
std::string binary_ply(bool big_endian, const std::vector<float>& xyz, const std::vector<std::vector<std::uint32_t>>& polygons) {
  std::string bytes = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex " + std::to_string(xyz.size() / 3) +
                      "\nproperty float x\nproperty float y\nproperty float z\nproperty double quality\n"
                      "element face " + std::to_string(polygons.size()) +
                      "\nproperty list int uint vertex_indices\nend_header\n";
  const auto put = [&](auto value) {
    char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(value));
    bytes.append(raw, sizeof(value));
  };
  for (size_t i = 0; i < xyz.size(); i += 3) {
    put(xyz[i]), put(xyz[i + 1]), put(xyz[i + 2]);
    put(1.5);
  }
  for (const auto& polygon : polygons) {
    put(static_cast<std::int32_t>(polygon.size()));
    for (const auto v : polygon) put(v);
  }
  return bytes;
}

TEST(ReadPly, BinaryBothEndiannesses) {
  ScratchDir dir;
  const std::vector<float> xyz = {0.1f, 0.2f, 0.3f, 1.f, 0.f, 0.f, 1.f, 1.f, -0.f, 0.f, 1e-30f, 7.f};
  for (const bool big : {false, true}) {
    const auto path = dir.write(big ? "be.ply" : "le.ply", binary_ply(big, xyz, {{0, 1, 2, 3}, {3, 2, 1}}));
    const TriMesh mesh = read_ply(path);
    ASSERT_EQ(mesh.n_vertices(), 4);
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(mesh.V(v, k), static_cast<double>(xyz[3 * v + k])) << big;
    EXPECT_EQ(mesh.F, faces({{0, 1, 2}, {0, 2, 3}, {3, 2, 1}}));
  }
}

TEST(ReadPly, MalformedFiles) {
  ScratchDir dir;
  const auto check = [&](const std::string& name, const std::string& text, const std::string& fragment,
                         std::optional<long> line) {
    const auto path = dir.write(name, text);
    expect_io_error([&] { (void)read_ply(path); }, path, fragment, line);
  };
  const std::vector<float> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  check("empty.ply", "", "empty file", std::nullopt);
  check("garbage.ply", "garbage\n", "not a PLY file", 1);
  check("no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", "end_header", std::nullopt);
  check("bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n", "real", 4);
  check("no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", "x, y or z", std::nullopt);
  std::string truncated = kAsciiPly.substr(0, kAsciiPly.find("0 1 0.5"));
  check("truncated_ascii.ply", truncated, "3 of 4 'vertex'", 19);
  std::string nan_ply = kAsciiPly;
  nan_ply.replace(nan_ply.find("1 1 0 1"), 5, "1 nan");
  check("nan_ascii.ply", nan_ply, "non-finite", 19);
  std::string out_of_range = kAsciiPly;
  out_of_range.replace(out_of_range.find("4 0 1 2 3"), 9, "4 0 1 2 9");
  check("range_ascii.ply", out_of_range, "out of range", 21);
  const std::string good = binary_ply(false, xyz, {{0, 1, 2}});
  check("truncated_binary.ply", good.substr(0, good.size() - 3), "truncated", std::nullopt);
  check("truncated_vertices.ply", good.substr(0, good.find("end_header\n") + 11 + 20), "truncated", std::nullopt);
  check("range_binary.ply", binary_ply(false, xyz, {{0, 1, 3}}), "out of range", std::nullopt);
  check("two_vertex_face.ply", binary_ply(true, xyz, {{0, 1}}), "at least 3", std::nullopt);
  check("nan_binary.ply", binary_ply(true, {0, 0, 0, 1, std::nanf(""), 0, 0, 1, 0}, {{0, 1, 2}}), "non-finite", std::nullopt);
}

// ---------------------------------------------------------------- STL

/// The 12 triangles of the unit cube, each with its own three corners.
std::vector<std::array<Vec3, 3>> cube_triangles() {
  const auto corner = [](int i) { return Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1); };
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<std::array<Vec3, 3>> triangles;
  for (const auto& q : quads) {
    triangles.push_back({corner(q[0]), corner(q[1]), corner(q[2])});
    triangles.push_back({corner(q[0]), corner(q[2]), corner(q[3])});
  }
  return triangles;
}

std::string ascii_stl(const std::vector<std::array<Vec3, 3>>& triangles) {
  std::string text = "solid cube\n";
  for (const auto& t : triangles) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& p : t)
      text += "      vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid cube\n";
}

std::string binary_stl(const std::vector<std::array<Vec3, 3>>& triangles, const std::string& header = "cube") {
  std::string bytes(80, ' ');
  bytes.replace(0, header.size(), header);
  const auto put = [&](auto value) { bytes.append(reinterpret_cast<const char*>(&value), sizeof(value)); };
  put(static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) put(0.0f);
    for (const auto& p : t)
      for (int k = 0; k < 3; ++k) put(static_cast<float>(p[k]));
    put(std::uint16_t{0});
  }
  return bytes;
}

void expect_welded_cube(const TriMesh& mesh) {
  ASSERT_EQ(mesh.n_vertices(), 8);
  ASSERT_EQ(mesh.n_faces(), 12);
  EXPECT_EQ(mesh.V.row(0), Eigen::RowVector3d(0, 0, 0));  // first occurrence order
  EXPECT_EQ(mesh.V.row(1), Eigen::RowVector3d(0, 1, 0));
  const auto triangles = cube_triangles();
  for (int f = 0; f < 12; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(mesh.vertex(mesh.F(f, k)), triangles[f][k]);
}

TEST(ReadStl, AsciiAndBinaryCubesWeldToEightVertices) {
  ScratchDir dir;
  expect_welded_cube(read_stl(dir.write("ascii.stl", ascii_stl(cube_triangles()))));
  expect_welded_cube(read_stl(dir.write("binary.stl", binary_stl(cube_triangles()))));
  // A binary header that starts with "solid" is still binary: the size decides.
  expect_welded_cube(read_stl(dir.write("solid_binary.stl", binary_stl(cube_triangles(), "solid liar"))));
}

TEST(ReadStl, NegativeZeroWeldsWithZero) {
  ScratchDir dir;
  auto triangles = cube_triangles();
  triangles[1][0] = Vec3(-0.0, -0.0, -0.0);
  EXPECT_EQ(read_stl(dir.write("minus_zero.stl", binary_stl(triangles))).n_vertices(), 8);
}

TEST(ReadStl, MalformedFiles) {
  ScratchDir dir;
  const auto check = [&](const std::string& name, const std::string& text, const std::string& fragment,
                         std::optional<long> line) {
    const auto path = dir.write(name, text);
    expect_io_error([&] { (void)read_stl(path); }, path, fragment, line);
  };
  const std::string ascii = ascii_stl(cube_triangles());
  const std::string binary = binary_stl(cube_triangles());
  check("empty.stl", "", "empty file", std::nullopt);
  check("short.stl", "abc", "truncated binary STL", std::nullopt);
  check("truncated_binary.stl", binary.substr(0, binary.size() - 10), "truncated", std::nullopt);
  check("truncated_ascii.stl", ascii.substr(0, ascii.find("endloop")), "truncated", 7);
  std::string garbage = ascii;
  garbage.replace(garbage.find("vertex 1"), 8, "vertex x");
  check("garbage_ascii.stl", garbage, "'x", std::nullopt);
  std::string nan_stl = ascii;
  nan_stl.replace(nan_stl.find("vertex "), 7, "vertex nan ");
  check("nan_ascii.stl", nan_stl, "non-finite", 4);
  auto triangles = cube_triangles();
  triangles[3][1] = Vec3(0, std::numeric_limits<double>::infinity(), 0);
  check("inf_binary.stl", binary_stl(triangles), "non-finite", std::nullopt);
  check("empty_solid.stl", "solid nothing\nendsolid nothing\n", "no triangles", std::nullopt);
}

// ---------------------------------------------------------------- XYZ and dispatch

TEST(ReadXyz, PointsWithAndWithoutNormals) {
  ScratchDir dir;
  const TriMesh mesh = read_xyz(dir.write("points.xyz", "# scan\n1 2 3\n4 5 6 0 0 1\n\n-1e-3 +2 3.5\n"));
  ASSERT_EQ(mesh.n_vertices(), 3);
  EXPECT_EQ(mesh.n_faces(), 0);
  EXPECT_EQ(mesh.V.row(2), Eigen::RowVector3d(-1e-3, 2, 3.5));
  const TriMesh counted = read_xyz(dir.write("counted.xyz", "2\n1 2 3 0 0 1\n4 5 6 0 1 0\n"));
  EXPECT_EQ(counted.n_vertices(), 2);
  EXPECT_EQ(counted.V.row(1), Eigen::RowVector3d(4, 5, 6));
  const auto short_count = dir.write("short.xyz", "3\n1 2 3\n4 5 6\n");
  expect_io_error([&] { (void)read_xyz(short_count); }, short_count, "declares 3 points", 3);
  const auto bad = dir.write("bad.xyz", "1 2 3\n4 5\n");
  expect_io_error([&] { (void)read_xyz(bad); }, bad, "found 2 values", 2);
  const auto nan = dir.write("nan.xyz", "1 2 3\n4 5 nan\n");
  expect_io_error([&] { (void)read_xyz(nan); }, nan, "non-finite", 2);
  const auto empty = dir.write("empty.xyz", "");
  expect_io_error([&] { (void)read_xyz(empty); }, empty, "empty file");
}

TEST(ReadMesh, DispatchesOnCaseInsensitiveExtension) {
  ScratchDir dir;
  EXPECT_EQ(read_mesh(dir.write("UPPER.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).n_faces(), 1);
  EXPECT_EQ(read_mesh(dir.write("a.Off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")).n_faces(), 1);
  const auto unknown = dir.write("mesh.foo", "v 0 0 0\n");
  expect_io_error([&] { (void)read_mesh(unknown); }, unknown, "unknown mesh format");
  const auto missing = dir / "missing.obj";
  expect_io_error([&] { (void)read_mesh(missing); }, missing, "not found");
  expect_io_error([&] { (void)read_mesh(dir / ""); }, dir / "", "folder");
}

}  // namespace
}  // namespace polyskel::io
