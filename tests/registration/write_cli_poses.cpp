// SPDX-License-Identifier: GPL-3.0-or-later
// Writes the meshes the registration CLI tests read: write_cli_poses FOLDER
//   source.obj  a bumpy tube          target.obj  it with a bent limb, rigidly moved
//   target2.obj another pose          other.obj   face 17 differs; smaller.obj fewer vertices
//   line.obj    collinear vertices (degenerate ROI), and line2.obj its rigid copy

#include <filesystem>
#include <numbers>
#include <random>

#include "polyskel/io/write_mesh.h"
#include "registration/articulated_pose.h"
#include "support/shapes.h"

int main(int argc, char** argv) {
  using namespace polyskel;
  if (argc != 2) return 1;
  const std::filesystem::path folder = argv[1];
  std::filesystem::create_directories(folder);
  const TriMesh source = test::bumpy_tube(60, 16);
  std::mt19937_64 rng(42);
  for (const auto& [name, degrees] : {std::pair{"target.obj", 40.0}, std::pair{"target2.obj", -25.0}}) {
    const test::Joint joint{Vec3(0.5, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), degrees * std::numbers::pi / 180.0, 0.1};
    const TriMesh target = test::transformed(test::bend(source, {joint}), test::random_rotation(rng),
                                             test::random_translation(rng, 2.0));
    io::write_obj(folder / name, target);
  }
  io::write_obj(folder / "source.obj", source);
  io::write_obj(folder / "smaller.obj", test::bumpy_tube(50, 16));
  TriMesh other = source;
  std::swap(other.F(17, 1), other.F(17, 2));
  io::write_obj(folder / "other.obj", other);
  TriMesh line;
  line.V.resize(6, 3);
  for (int i = 0; i < 6; ++i) line.V.row(i) = Vec3(i, 0.5 * i, 0).transpose();
  line.F.resize(4, 3);
  line.F << 0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4;
  io::write_obj(folder / "line.obj", line);
  io::write_obj(folder / "line2.obj", test::transformed(line, Eigen::Matrix3d::Identity(), Vec3(1, 2, 3)));
  return 0;
}
