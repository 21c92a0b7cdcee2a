// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/io/volume_io.h"

#include <gtest/gtest.h>

#include "io/io_test_util.h"

namespace polyskel::io {
namespace {

using test::expect_io_error;
using test::ScratchDir;

/// Two hexahedra side by side along X, with awkward coordinates.
HexMesh two_hexes() {
  HexMesh mesh;
  mesh.V.resize(12, 3);
  for (int i = 0; i < 12; ++i) {
    const int x = i % 3, y = (i / 3) % 2, z = i / 6;
    mesh.V.row(i) << x / 3.0, y * 0.1, z + 1e-17 * i;
  }
  mesh.H.resize(2, 8);
  for (int c = 0; c < 2; ++c) mesh.H.row(c) << c, c + 1, c + 4, c + 3, c + 6, c + 7, c + 10, c + 9;
  return mesh;
}

TetMesh one_tet_pair() {
  TetMesh mesh;
  mesh.V.resize(5, 3);
  mesh.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1.0 / 3.0, 1.0 / 7.0, -1;
  mesh.T.resize(2, 4);
  mesh.T << 0, 1, 2, 3, 0, 2, 1, 4;
  return mesh;
}

TEST(VolumeIo, MeditTetRoundTripWithBoundary) {
  ScratchDir dir;
  const TetMesh mesh = one_tet_pair();
  Eigen::MatrixX3i boundary(2, 3);
  boundary << 0, 1, 3, 1, 2, 3;
  write_medit(dir / "tets.mesh", mesh, boundary);
  const VolumeMesh back = read_medit(dir / "tets.mesh");
  EXPECT_EQ(back.V, mesh.V);
  EXPECT_EQ(back.T, mesh.T);
  EXPECT_EQ(back.triangles, boundary);
  EXPECT_EQ(back.H.rows(), 0);
  EXPECT_EQ(read_medit_tets(dir / "tets.mesh").T, mesh.T);
  expect_io_error([&] { (void)read_medit_hexes(dir / "tets.mesh"); }, dir / "tets.mesh", "no Hexahedra");
}

TEST(VolumeIo, MeditHexRoundTripWithBoundary) {
  ScratchDir dir;
  const HexMesh mesh = two_hexes();
  QuadMatrix quads(1, 4);
  quads << 0, 1, 4, 3;
  write_medit(dir / "hexes.mesh", mesh, quads);
  const HexMesh back = read_medit_hexes(dir / "hexes.mesh");
  EXPECT_EQ(back.V, mesh.V);
  EXPECT_EQ(back.H, mesh.H);
  EXPECT_EQ(read_medit(dir / "hexes.mesh").quads, quads);
}

TEST(VolumeIo, MeditSkipsUnknownSectionsAndAcceptsLayoutVariants) {
  ScratchDir dir;
  const auto path = dir.write("variants.mesh",
                              "MeshVersionFormatted 1\n# comment\nDimension\n3\n"
                              "Vertices\n4\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n"
                              "Edges\n2\n1 2 0\n2 3 0\nCorners\n1\n1\n"
                              "NormalAtVertices\n1\n1 1\n"
                              "Tetrahedra\n1\n1 2 3 4 7\nEnd\n");
  const VolumeMesh mesh = read_medit(path);
  EXPECT_EQ(mesh.V.rows(), 4);
  ASSERT_EQ(mesh.T.rows(), 1);
  EXPECT_EQ(mesh.T.row(0), Eigen::RowVector4i(0, 1, 2, 3));
}

TEST(VolumeIo, MeditMalformedFiles) {
  ScratchDir dir;
  const std::string head = "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";
  const auto check = [&](const std::string& name, const std::string& text, const std::string& fragment,
                         std::optional<long> line) {
    const auto path = dir.write(name, text);
    expect_io_error([&] { (void)read_medit(path); }, path, fragment, line);
  };
  check("empty.mesh", "", "empty file", std::nullopt);
  check("truncated.mesh", head + "Tetrahedra\n2\n1 2 3 4 0\n", "1 of 2 Tetrahedra", 11);
  check("truncated_vertices.mesh", head.substr(0, head.find("0 1 0 0")), "2 of 4 Vertices", 6);
  check("zero_index.mesh", head + "Tetrahedra\n1\n0 1 2 3 0\n", "start at 1", 11);
  check("range.mesh", head + "Tetrahedra\n1\n1 2 3 5 0\n", "has 4 vertices", std::nullopt);
  check("nan.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\nnan 0 0 0\n", "non-finite", 5);
  check("garbage.mesh", head + "42\n", "section keyword", 9);
  check("two_d.mesh", "MeshVersionFormatted 2\nDimension 2\n", "3D", 2);
  check("not_medit.mesh", "Vertices\n1\n0 0 0 0\n", "MeshVersionFormatted", std::nullopt);
}

TEST(VolumeIo, VtkRoundTripForTetsAndHexes) {
  ScratchDir dir;
  const TetMesh tets = one_tet_pair();
  write_vtk(dir / "tets.vtk", tets, {{"quality", Eigen::Vector2d(0.5, 1.0 / 3.0)}});
  const VolumeMesh tets_back = read_vtk(dir / "tets.vtk");
  EXPECT_EQ(tets_back.V, tets.V);
  EXPECT_EQ(tets_back.T, tets.T);
  const HexMesh hexes = two_hexes();
  write_vtk(dir / "hexes.vtk", hexes);
  const VolumeMesh hexes_back = read_vtk(dir / "hexes.vtk");
  EXPECT_EQ(hexes_back.V, hexes.V);
  EXPECT_EQ(hexes_back.H, hexes.H);
  EXPECT_THROW(write_vtk(dir / "bad.vtk", hexes, {{"wrong size", Eigen::VectorXd(5)}}), InvalidInputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.vtk"));
}

TEST(VolumeIo, RealModelsWhenPresent) {
  const std::filesystem::path shared = POLYSKEL_SHARED_DIR;
  const auto hex_path = shared / "data/polycube/rockerarm_hex_cinolib.mesh";
  const auto tet_path = shared / "data/skeleton/octopus-low.mesh";
  if (!std::filesystem::exists(hex_path) || !std::filesystem::exists(tet_path))
    GTEST_SKIP() << "shared data not present";
  const VolumeMesh hexes = read_medit(hex_path);
  EXPECT_GT(hexes.H.rows(), 0);
  EXPECT_GT(hexes.quads.rows(), 0);
  EXPECT_LT(hexes.H.maxCoeff(), hexes.V.rows());
  const VolumeMesh tets = read_medit(tet_path);
  EXPECT_GT(tets.T.rows(), 0);
  EXPECT_GT(tets.triangles.rows(), 0);
}

}  // namespace
}  // namespace polyskel::io
