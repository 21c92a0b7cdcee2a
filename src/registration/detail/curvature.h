// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include "polyskel/registration/gaussian_curvature.h"
#include "registration/detail/one_ring.h"

namespace polyskel::registration::detail {
/// compute_gaussian_curvature with precomputed one-rings (shared by both poses).
GaussianCurvature gaussian_curvature(const TriMesh& mesh, const OneRings& rings);
}  // namespace polyskel::registration::detail
