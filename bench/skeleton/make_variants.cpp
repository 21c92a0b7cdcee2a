// SPDX-License-Identifier: GPL-3.0-or-later
// Robustness inputs for the skeleton benchmarks (thesis Table 5.1, Fig. 5.10), a bench tool, not
// library code:
//   skeleton_make_variants noise IN OUT SIGMA_REL [SEED]   Gaussian vertex noise, sigma = SIGMA_REL * diagonal
//   skeleton_make_variants decimate IN OUT FACTOR          vertex clustering to ~#F / FACTOR faces
//   skeleton_make_variants sample IN OUT.xyz N [SIGMA_REL] [SEED]
//                                                          N area-uniform surface points (unoriented
//                                                          cloud), Gaussian noise SIGMA_REL * diagonal

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <random>

#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/io/read_mesh.h"
#include "polyskel/io/write_mesh.h"

using namespace polyskel;

namespace {

TriMesh add_noise(TriMesh mesh, double sigma_rel, std::uint64_t seed) {
  const double sigma = sigma_rel * geometry::bounding_box(mesh.V).diagonal();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    for (int c = 0; c < 3; ++c) mesh.V(v, c) += g(rng);
  return mesh;
}

// Vertex clustering (Rossignac-Borrel): snap vertices to a grid, one vertex per cell at the mean,
// drop faces that collapse. Cell size found by bisection for the target face count.
TriMesh cluster(const TriMesh& mesh, double cell) {
  const BoundingBox box = geometry::bounding_box(mesh.V);
  std::map<std::array<long, 3>, int> cell_id;
  std::vector<int> map(static_cast<std::size_t>(mesh.n_vertices()));
  std::vector<Vec3> sum;
  std::vector<int> count;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const Vec3 q = (mesh.vertex(v) - box.min) / cell;
    const std::array<long, 3> key{std::lround(std::floor(q.x())), std::lround(std::floor(q.y())),
                                  std::lround(std::floor(q.z()))};
    const auto [it, inserted] = cell_id.try_emplace(key, static_cast<int>(sum.size()));
    if (inserted) {
      sum.push_back(Vec3::Zero());
      count.push_back(0);
    }
    map[static_cast<std::size_t>(v)] = it->second;
    sum[static_cast<std::size_t>(it->second)] += mesh.vertex(v);
    ++count[static_cast<std::size_t>(it->second)];
  }
  TriMesh out;
  out.V.resize(static_cast<Eigen::Index>(sum.size()), 3);
  for (std::size_t i = 0; i < sum.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = (sum[i] / count[i]).transpose();
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int a = map[static_cast<std::size_t>(mesh.F(f, 0))], b = map[static_cast<std::size_t>(mesh.F(f, 1))],
              c = map[static_cast<std::size_t>(mesh.F(f, 2))];
    if (a != b && b != c && a != c) faces.push_back({a, b, c});
  }
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) out.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return out;
}

TriMesh decimate(const TriMesh& mesh, double factor) {
  const double target = mesh.n_faces() / factor;
  double lo = 1e-6 * geometry::bounding_box(mesh.V).diagonal(), hi = 0.2 * geometry::bounding_box(mesh.V).diagonal();
  TriMesh best = mesh;
  for (int it = 0; it < 40; ++it) {
    const double mid = std::sqrt(lo * hi);
    TriMesh m = cluster(mesh, mid);
    if (m.n_faces() > target) lo = mid;
    else hi = mid;
    best = std::move(m);
    if (std::abs(best.n_faces() - target) < 0.02 * target) break;
  }
  return best;
}

// Area-uniform random samples of the surface (a point cloud of a shape whose mesh is known, so
// its skeleton can be checked against the mesh), with optional Gaussian noise.
Eigen::MatrixX3d sample_surface(const TriMesh& mesh, int n, double sigma_rel, std::uint64_t seed) {
  std::vector<double> cumulative(static_cast<std::size_t>(mesh.n_faces()));
  double total = 0.0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative[static_cast<std::size_t>(f)] = total;
  }
  const double sigma = sigma_rel * geometry::bounding_box(mesh.V).diagonal();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, sigma > 0.0 ? sigma : 1.0);
  Eigen::MatrixX3d out(n, 3);
  for (int i = 0; i < n; ++i) {
    const auto f = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin());
    const int face = std::min(f, mesh.n_faces() - 1);
    double s = u(rng), t = u(rng);
    if (s + t > 1.0) {
      s = 1.0 - s;
      t = 1.0 - t;
    }
    const Vec3 a = mesh.vertex(mesh.F(face, 0)), b = mesh.vertex(mesh.F(face, 1)), c = mesh.vertex(mesh.F(face, 2));
    Vec3 p = a + s * (b - a) + t * (c - a);
    if (sigma > 0.0) p += Vec3(g(rng), g(rng), g(rng));
    out.row(i) = p.transpose();
  }
  return out;
}

void write_xyz(const std::string& path, const Eigen::MatrixX3d& points) {
  std::ofstream file(path);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    file << fmt::format("{:.9g} {:.9g} {:.9g}\n", points(i, 0), points(i, 1), points(i, 2));
  if (!file) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 5) {
      std::cerr << "usage: skeleton_make_variants noise IN OUT SIGMA_REL [SEED] | decimate IN OUT FACTOR | sample IN OUT.xyz N [SIGMA_REL] [SEED]\n";
      return 1;
    }
    const std::string mode = argv[1];
    const TriMesh in = io::read_mesh(argv[2]);
    if (mode == "sample") {
      const Eigen::MatrixX3d points = sample_surface(in, std::stoi(argv[4]), argc > 5 ? std::stod(argv[5]) : 0.0,
                                                     argc > 6 ? std::stoull(argv[6]) : 1);
      write_xyz(argv[3], points);
      std::cout << fmt::format("{}: {} points\n", argv[3], points.rows());
      return 0;
    }
    const TriMesh out = mode == "noise" ? add_noise(in, std::stod(argv[4]), argc > 5 ? std::stoull(argv[5]) : 1)
                                        : decimate(in, std::stod(argv[4]));
    io::write_mesh(argv[3], out);
    std::cout << fmt::format("{}: {} faces -> {} faces\n", argv[3], in.n_faces(), out.n_faces());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "skeleton_make_variants: " << e.what() << "\n";
    return 2;
  }
}
