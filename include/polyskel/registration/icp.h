// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Plain point-to-point ICP, the baseline pose registration is compared with in bench/.
///
/// References:
/// - P. J. Besl, N. D. McKay. "A Method for Registration of 3-D Shapes". IEEE PAMI 14(2),
///   1992 ([BM92] in the thesis, Appendix A.1).

#include <Eigen/Core>

#include "polyskel/registration/rigid_fit.h"

namespace polyskel::registration {

struct IcpOptions {
  int max_iterations = 100;         ///< iteration cap. Default 100.
  /// Stop when the RMS changes by less than this fraction of the target's bounding-box
  /// diagonal between two iterations. Default 1e-9.
  double tolerance_rel = 1e-9;
  void validate() const;  ///< @throws InvalidInputError naming the field
};

struct IcpResult {
  RigidMotion motion;     ///< maps source onto target
  int iterations = 0;
  bool converged = false; ///< tolerance reached before max_iterations
  double rms = 0.0;       ///< RMS nearest-neighbour distance at the end
};

/// Point-to-point ICP from `initial`: each source point is matched to its nearest target
/// point (kd-tree), then the rigid motion is refitted (Eq. A.6-A.10) until the RMS stalls.
/// Uses no correspondence knowledge: that is what makes it the baseline.
/// @throws InvalidInputError on empty inputs or invalid options.
IcpResult icp_point_to_point(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                             const IcpOptions& options = {}, const RigidMotion& initial = {});

}  // namespace polyskel::registration
