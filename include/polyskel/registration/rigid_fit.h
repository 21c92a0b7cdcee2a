// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Least-squares rigid motion between corresponding point sets (Kabsch / SVD).
///
/// References:
/// - M. Livesu, PhD thesis, Appendix A.4, Eq. A.5-A.10 (translation from the centroids,
///   rotation from the SVD of the covariance, determinant guard against reflections).
/// - O. Sorkine. "Least-Squares Rigid Motion Using SVD". Technical note, 2009 ([Sor09]).
/// - W. Kabsch. "A solution for the best rotation to relate two sets of vectors".
///   Acta Crystallographica A32, 1976.

#include <span>
#include <string>

#include <Eigen/Core>

#include "polyskel/core/types.h"

namespace polyskel::registration {

/// p -> rotation * p + translation (the T of Eq. A.5).
struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();

  /// The 4x4 homogeneous matrix [R t; 0 1] of Eq. A.5.
  [[nodiscard]] Eigen::Matrix4d matrix() const;
  [[nodiscard]] Vec3 apply(const Vec3& p) const { return rotation * p + translation; }
  /// Rotation angle in radians (0 for the identity).
  [[nodiscard]] double angle() const;
  /// this o other: first `other`, then `this`.
  [[nodiscard]] RigidMotion compose(const RigidMotion& other) const;
  [[nodiscard]] RigidMotion inverse() const;
};

struct RigidFitOptions {
  /// The fit is degenerate (rotation not unique) when the second singular value of the
  /// covariance X Y^T (Eq. A.10) is below this fraction of the first: fewer than 3
  /// non-collinear points. Beyond the thesis. Default 1e-10.
  double collinearity_tolerance = 1e-10;
  void validate() const;  ///< @throws InvalidInputError naming the field
};

struct RigidFitResult {
  RigidMotion motion;           ///< identity when !valid (never NaN)
  bool valid = false;
  std::string invalid_reason;   ///< why the fit is degenerate, "" when valid
  int n_points = 0;             ///< number of correspondences used
  double rms = 0.0;             ///< RMS of |T(p_i) - p'_i| over the points used (0 when !valid)
};

/// Rigid motion minimising sum_i |R p_i + t - p'_i|^2 over the rows `indices` of `source`
/// (p_i) and `target` (p'_i) (Eq. A.6-A.10). Fewer than 3 points, coincident or collinear
/// points, or non-finite coordinates give valid == false and the identity.
/// @pre source and target have the same number of rows; indices are rows of both.
/// @throws InvalidInputError when they do not.
RigidFitResult fit_rigid_motion(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                                std::span<const int> indices, const RigidFitOptions& options = {});

/// Weighted least squares: minimises sum_k w_k |R p_k + t - p'_k|^2 over the rows indices[k]
/// (weights[k] = w_k >= 0, e.g. vertex areas, so that the fit does not depend on the sampling
/// density). Same degenerate cases as above, plus weights summing to zero.
/// @throws InvalidInputError on a size mismatch or a negative / non-finite weight.
RigidFitResult fit_rigid_motion_weighted(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                                         std::span<const int> indices, std::span<const double> weights,
                                         const RigidFitOptions& options = {});

/// The same over all rows.
RigidFitResult fit_rigid_motion(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                                const RigidFitOptions& options = {});

/// Every row moved by `motion`.
Eigen::MatrixX3d apply_rigid_motion(const RigidMotion& motion, const Eigen::MatrixX3d& V);

/// RMS of |a_i - b_i| over `indices` (over all rows when `indices` is empty).
double rms_distance(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b,
                    std::span<const int> indices = {});

}  // namespace polyskel::registration
