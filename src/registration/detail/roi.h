// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include "polyskel/registration/gaussian_curvature.h"
#include "polyskel/registration/region_of_interest.h"
#include "registration/detail/one_ring.h"

namespace polyskel::registration::detail {
/// find_roi_candidates on precomputed one-rings and curvatures (connectivity already checked).
RoiCandidates roi_candidates(const OneRings& rings, const GaussianCurvature& source,
                             const GaussianCurvature& target, const RoiOptions& options);
}  // namespace polyskel::registration::detail
