// SPDX-License-Identifier: GPL-3.0-or-later
// bench_io [MESH ...]: best-of-5 read time per file, and write times for OBJ/OFF/PLY, on a
// generated 100K-face torus plus the given files (default: the biggest shared models).

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>

#include "polyskel/io/read_mesh.h"
#include "polyskel/io/write_mesh.h"

namespace {

using polyskel::TriMesh;

double best_seconds(const std::function<void()>& run, int repeats = 5) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

TriMesh torus(int n_major, int n_minor) {
  TriMesh mesh;
  mesh.V.resize(n_major * n_minor, 3);
  mesh.F.resize(2 * n_major * n_minor, 3);
  const double two_pi = 2 * std::numbers::pi;
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      const double u = two_pi * i / n_major, w = two_pi * j / n_minor;
      mesh.V.row(i * n_minor + j) << (1 + 0.3 * std::cos(w)) * std::cos(u), (1 + 0.3 * std::cos(w)) * std::sin(u),
          0.3 * std::sin(w);
      const int a = i * n_minor + j, b = ((i + 1) % n_major) * n_minor + j;
      const int c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor, d = i * n_minor + (j + 1) % n_minor;
      mesh.F.row(2 * a) << a, b, c;
      mesh.F.row(2 * a + 1) << a, c, d;
    }
  return mesh;
}

void bench_file(const std::filesystem::path& path) {
  TriMesh mesh;
  const double seconds = best_seconds([&] { mesh = polyskel::io::read_mesh(path); });
  fmt::print("read  {:<48} {:>8} V {:>8} F {:>8.1f} MB {:>8.3f} s\n", path.filename().string(), mesh.n_vertices(),
             mesh.n_faces(), std::filesystem::file_size(path) / 1e6, seconds);
}

}  // namespace

int main(int argc, char** argv) {
  const auto scratch = std::filesystem::temp_directory_path() / "polyskel_bench_io";
  std::filesystem::create_directories(scratch);
  const TriMesh big = torus(250, 200);  // 100,000 faces
  for (const std::string extension : {".obj", ".off", ".ply", ".stl"}) {
    const auto path = scratch / ("torus100k" + extension);
    const double seconds = best_seconds([&] { polyskel::io::write_mesh(path, big); });
    fmt::print("write {:<48} {:>8} V {:>8} F {:>8.1f} MB {:>8.3f} s\n", path.filename().string(), big.n_vertices(),
               big.n_faces(), std::filesystem::file_size(path) / 1e6, seconds);
    bench_file(path);
  }
  std::vector<std::filesystem::path> files(argv + 1, argv + argc);
  if (files.empty()) {
    const std::filesystem::path shared = POLYSKEL_SHARED_DIR;
    for (const char* name : {"data/polycube/lion_vase_tri.off", "data/skeleton/horse_cyberware.off",
                             "data/skeleton/horse_cyberware.ply", "data/cad/nightmare_pipe_helix_CAD.stl"})
      if (std::filesystem::exists(shared / name)) files.push_back(shared / name);
  }
  for (const auto& file : files) bench_file(file);
  std::filesystem::remove_all(scratch);
  return 0;
}
