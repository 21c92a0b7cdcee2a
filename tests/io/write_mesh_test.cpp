// SPDX-License-Identifier: GPL-3.0-or-later
// Writer/reader round trips: positions bit-exact for the text and double formats, faces
// identical, colours preserved; outputs are written atomically.

#include "polyskel/io/write_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "io/io_test_util.h"
#include "polyskel/io/read_mesh.h"
#include "support/shapes.h"

namespace polyskel::io {
namespace {

using test::ScratchDir;

/// A torus with awkward coordinates (rotated, shifted, one tiny and one huge vertex) so
/// that any precision loss shows.
TriMesh awkward_mesh() {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  TriMesh mesh = test::transformed(test::torus(1.0, 0.3, 12, 8), rotation, Vec3(1e-3, -7.25, 1.0 / 3.0));
  mesh.V(0, 0) = 1e-300;
  mesh.V(1, 1) = -1.2345678901234567e200;
  mesh.V(2, 2) = std::nextafter(1.0, 2.0);
  return mesh;
}

TEST(WriteMesh, TextAndDoubleFormatsRoundTripBitExactly) {
  ScratchDir dir;
  const TriMesh mesh = awkward_mesh();
  for (const std::string name : {"m.obj", "m.off", "m.ply"}) {
    write_mesh(dir / name, mesh);
    const TriMesh back = read_mesh(dir / name);
    EXPECT_EQ(back.V, mesh.V) << name;  // exact equality, no tolerance
    EXPECT_EQ(back.F, mesh.F) << name;
  }
  write_ply(dir / "ascii.ply", mesh, std::nullopt, /*ascii=*/true);
  const TriMesh back = read_ply(dir / "ascii.ply");
  EXPECT_EQ(back.V, mesh.V);
  EXPECT_EQ(back.F, mesh.F);
}

TEST(WriteMesh, PlyFaceColoursRoundTripInBothEncodings) {
  ScratchDir dir;
  const TriMesh mesh = test::icosphere(1);
  FaceColors colors(mesh.n_faces(), 3);
  for (int f = 0; f < mesh.n_faces(); ++f)
    colors.row(f) << static_cast<unsigned char>(f), static_cast<unsigned char>(255 - f),
        static_cast<unsigned char>((7 * f) % 256);
  for (const bool ascii : {false, true}) {
    const auto path = dir / (ascii ? "ascii.ply" : "binary.ply");
    write_ply(path, mesh, colors, ascii);
    std::optional<FaceColors> back_colors;
    const TriMesh back = read_ply(path, back_colors);
    EXPECT_EQ(back.V, mesh.V);
    EXPECT_EQ(back.F, mesh.F);
    ASSERT_TRUE(back_colors.has_value());
    EXPECT_EQ(*back_colors, colors);
  }
  std::optional<FaceColors> none;
  write_ply(dir / "plain.ply", mesh);
  (void)read_ply(dir / "plain.ply", none);
  EXPECT_FALSE(none.has_value());
}

TEST(WriteMesh, StlRoundTripsThroughFloatAndWelds) {
  ScratchDir dir;
  const TriMesh mesh = test::grid_cube(3);
  write_stl(dir / "cube.stl", mesh);
  const TriMesh back = read_stl(dir / "cube.stl");
  // grid_cube has no duplicate vertices and its coordinates are floats already (k/3 rounds):
  // welding recovers every vertex, and each triangle's corners come back in order.
  EXPECT_EQ(back.n_vertices(), mesh.n_vertices());
  ASSERT_EQ(back.n_faces(), mesh.n_faces());
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(back.vertex(back.F(f, k)), mesh.vertex(mesh.F(f, k)).cast<float>().cast<double>());
}

TEST(WriteMesh, PointSetsRoundTripWhereTheFormatAllows) {
  ScratchDir dir;
  TriMesh points;
  points.V = Eigen::MatrixX3d::Random(10, 3);
  for (const std::string name : {"p.obj", "p.off", "p.ply"}) {
    write_mesh(dir / name, points);
    const TriMesh back = read_mesh(dir / name);
    EXPECT_EQ(back.V, points.V) << name;
    EXPECT_EQ(back.n_faces(), 0) << name;
  }
  EXPECT_THROW(write_stl(dir / "p.stl", points), InvalidInputError);
}

TEST(WriteMesh, RefusesBadInputAndLeavesNoFile) {
  ScratchDir dir;
  TriMesh mesh = test::icosphere(0);
  EXPECT_THROW(write_mesh(dir / "m.xyz", mesh), IoError);
  EXPECT_THROW(write_ply(dir / "c.ply", mesh, FaceColors(3, 3)), InvalidInputError);
  EXPECT_THROW(write_obj(dir / "missing_folder" / "m.obj", mesh), IoError);
  mesh.F(0, 0) = mesh.n_vertices();
  EXPECT_THROW(write_off(dir / "bad.off", mesh), InvalidInputError);
  mesh = test::icosphere(0);
  mesh.V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(write_obj(dir / "nan.obj", mesh), InvalidInputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir / ""));
}

}  // namespace
}  // namespace polyskel::io
