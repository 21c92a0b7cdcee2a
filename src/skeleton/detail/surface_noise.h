// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the skeleton module: vertex noise of a triangle mesh, estimated and smoothed away
// (the naive method's handling of noisy meshes, Table 5.1 / Fig. 5.10; see naive_skeleton.h).

#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::skeleton::detail {

/// Vertex neighbours in compressed rows, one entry per face edge at the vertex (so each
/// neighbour counts once per face it shares: on a closed manifold twice, i.e. uniform weights).
struct VertexRing {
  std::vector<int> start;  ///< n_vertices + 1
  std::vector<int> neighbour;
};
VertexRing vertex_ring(const TriMesh& mesh);

/// Standard deviation (per coordinate, model units) of independent Gaussian vertex noise, from
/// the umbrella Laplacian L_i = mean of the neighbours - v_i: with v = c + e, e ~ N(0, s^2 I) and
/// a smooth c (L(c) ~ curvature x edge^2, small), E|L_i|^2 = 3 s^2 (1 + 1 / n_i) over n_i
/// neighbours, so s^2 = mean_i |L_i|^2 / (3 (1 + 1 / n_i)). On a clean mesh it measures the
/// curvature term instead (0.12 edge lengths on the horse): use it only where noise is known.
double vertex_noise_sigma(const TriMesh& mesh, const VertexRing& ring);

/// Uniform-weight Laplacian smoothing, `steps` steps of v <- v + lambda L(v), all vertices from
/// the previous step's positions (deterministic whatever the thread count).
void laplacian_smooth_vertices(TriMesh& mesh, const VertexRing& ring, int steps, double lambda);

/// Steps of laplacian_smooth_vertices(lambda) that average independent vertex noise of `sigma`
/// down to `residual` (same unit). On a regular triangulation one step adds lambda / 2 edge^2 of
/// variance per axis to the smoothing kernel, so n steps average N = 4 pi rho (n lambda / 2) =
/// (4 pi / sqrt 3) n lambda vertices (density rho = 2 / sqrt 3 per edge^2), and the noise left is
/// sigma / sqrt(1 + N): n = ((sigma / residual)^2 - 1) / (7.255 lambda), rounded up.
int denoising_steps(double sigma, double residual, double lambda);

}  // namespace polyskel::skeleton::detail
