// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/icp.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "polyskel/core/error.h"
#include "polyskel/geometry/mesh_measures.h"
#include "registration/detail/kd_tree.h"

namespace polyskel::registration {

void IcpOptions::validate() const {
  if (max_iterations < 1)
    throw InvalidInputError(fmt::format("IcpOptions.max_iterations must be >= 1, got {}", max_iterations));
  if (!(tolerance_rel >= 0.0 && std::isfinite(tolerance_rel)))
    throw InvalidInputError(fmt::format("IcpOptions.tolerance_rel must be >= 0, got {}", tolerance_rel));
}

IcpResult icp_point_to_point(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                             const IcpOptions& options, const RigidMotion& initial) {
  options.validate();
  if (source.rows() < 3 || target.rows() < 1)
    throw InvalidInputError("ICP needs at least 3 source points and 1 target point");
  const detail::KdTree tree(target);
  const double tolerance = options.tolerance_rel * geometry::bounding_box(target).diagonal();
  IcpResult result;
  result.motion = initial;
  const int n = static_cast<int>(source.rows());
  Eigen::MatrixX3d matched(n, 3);
  std::vector<int> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  double previous_rms = -1.0;
  for (result.iterations = 1; result.iterations <= options.max_iterations; ++result.iterations) {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1024), [&](const tbb::blocked_range<int>& range) {
      for (int i = range.begin(); i < range.end(); ++i)
        matched.row(i) = target.row(tree.nearest(result.motion.apply(source.row(i).transpose())));
    });
    result.rms = rms_distance(apply_rigid_motion(result.motion, source), matched);
    if (previous_rms >= 0.0 && std::abs(previous_rms - result.rms) <= tolerance) {
      result.converged = true;
      break;
    }
    previous_rms = result.rms;
    const RigidFitResult fit = fit_rigid_motion(source, matched, all);
    if (!fit.valid) break;
    result.motion = fit.motion;
  }
  result.iterations = std::min(result.iterations, options.max_iterations);
  return result;
}

}  // namespace polyskel::registration
