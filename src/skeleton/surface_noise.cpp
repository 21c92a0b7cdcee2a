// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/surface_noise.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace polyskel::skeleton::detail {

VertexRing vertex_ring(const TriMesh& mesh) {
  const int nv = mesh.n_vertices();
  VertexRing ring;
  ring.start.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c) ring.start[static_cast<std::size_t>(mesh.F(f, c)) + 1] += 2;
  for (int v = 0; v < nv; ++v) ring.start[static_cast<std::size_t>(v) + 1] += ring.start[static_cast<std::size_t>(v)];
  ring.neighbour.resize(static_cast<std::size_t>(ring.start.back()));
  std::vector<int> fill(ring.start.begin(), ring.start.end() - 1);
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(f, c);
      auto& at = fill[static_cast<std::size_t>(v)];
      ring.neighbour[static_cast<std::size_t>(at++)] = mesh.F(f, (c + 1) % 3);
      ring.neighbour[static_cast<std::size_t>(at++)] = mesh.F(f, (c + 2) % 3);
    }
  return ring;
}

namespace {

// Umbrella Laplacian of vertex v (zero for an isolated vertex).
Vec3 umbrella(const Eigen::MatrixX3d& V, const VertexRing& ring, int v) {
  const int b = ring.start[static_cast<std::size_t>(v)], e = ring.start[static_cast<std::size_t>(v) + 1];
  if (b == e) return Vec3::Zero();
  Vec3 sum = Vec3::Zero();
  for (int k = b; k < e; ++k) sum += V.row(ring.neighbour[static_cast<std::size_t>(k)]).transpose();
  return sum / static_cast<double>(e - b) - V.row(v).transpose();
}

}  // namespace

double vertex_noise_sigma(const TriMesh& mesh, const VertexRing& ring) {
  double sum = 0.0;
  int counted = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const int n = (ring.start[static_cast<std::size_t>(v) + 1] - ring.start[static_cast<std::size_t>(v)]) / 2;
    if (n == 0) continue;
    sum += umbrella(mesh.V, ring, v).squaredNorm() / (3.0 * (1.0 + 1.0 / n));
    ++counted;
  }
  return counted > 0 ? std::sqrt(sum / counted) : 0.0;
}

void laplacian_smooth_vertices(TriMesh& mesh, const VertexRing& ring, int steps, double lambda) {
  Eigen::MatrixX3d next(mesh.V.rows(), 3);
  for (int s = 0; s < steps; ++s) {
    tbb::parallel_for(0, mesh.n_vertices(), [&](int v) {
      next.row(v) = mesh.V.row(v) + lambda * umbrella(mesh.V, ring, v).transpose();
    });
    mesh.V.swap(next);
  }
}

int denoising_steps(double sigma, double residual, double lambda) {
  if (!(sigma > residual) || !(residual > 0.0) || !(lambda > 0.0)) return 0;
  const double kernel_vertices = 4.0 * M_PI / std::sqrt(3.0) * lambda;  // per step
  const double ratio = sigma / residual;
  return static_cast<int>(std::ceil((ratio * ratio - 1.0) / kernel_vertices));
}

}  // namespace polyskel::skeleton::detail
