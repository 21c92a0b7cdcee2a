// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/rigid_fit.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "polyskel/core/error.h"

namespace polyskel::registration {

Eigen::Matrix4d RigidMotion::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotation;
  T.topRightCorner<3, 1>() = translation;
  return T;
}

double RigidMotion::angle() const {
  // acos is ill-conditioned near 0: use the axis-angle of Eigen, which goes through atan2.
  return Eigen::AngleAxisd(rotation).angle();
}

RigidMotion RigidMotion::compose(const RigidMotion& other) const {
  return {rotation * other.rotation, rotation * other.translation + translation};
}

RigidMotion RigidMotion::inverse() const {
  return {rotation.transpose(), -(rotation.transpose() * translation)};
}

void RigidFitOptions::validate() const {
  if (!(collinearity_tolerance >= 0.0 && collinearity_tolerance < 1.0))
    throw InvalidInputError(fmt::format("RigidFitOptions.collinearity_tolerance must be in [0,1), got {}",
                                        collinearity_tolerance));
}

namespace {

RigidFitResult degenerate(int n_points, std::string reason) {
  RigidFitResult result;
  result.n_points = n_points;
  result.invalid_reason = std::move(reason);
  return result;
}

}  // namespace

RigidFitResult fit_rigid_motion(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                                std::span<const int> indices, const RigidFitOptions& options) {
  options.validate();
  if (source.rows() != target.rows())
    throw InvalidInputError(fmt::format("rigid fit: {} source points but {} target points",
                                        source.rows(), target.rows()));
  for (int i : indices)
    if (i < 0 || i >= source.rows())
      throw InvalidInputError(fmt::format("rigid fit: index {} out of range [0,{})", i, source.rows()));
  const int n = static_cast<int>(indices.size());
  if (n < 3) return degenerate(n, fmt::format("{} point(s): a rigid fit needs 3 non-collinear points", n));

  // Eq. A.8: centroids; Eq. A.9: centred vectors. Two passes keep the covariance accurate
  // far from the origin (the 1e-9 recovery test depends on it).
  Vec3 centroid = Vec3::Zero(), centroid_target = Vec3::Zero();
  for (int i : indices) {
    centroid += source.row(i).transpose();
    centroid_target += target.row(i).transpose();
  }
  centroid /= n;
  centroid_target /= n;
  if (!centroid.allFinite() || !centroid_target.allFinite())
    return degenerate(n, "non-finite coordinates");
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // X Y^T of Eq. A.10
  for (int i : indices)
    covariance += (source.row(i).transpose() - centroid) * (target.row(i).transpose() - centroid_target).transpose();

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 singular = svd.singularValues();
  if (!(singular(0) > 0.0))
    return degenerate(n, fmt::format("{} points, all coincident", n));
  // Rank < 2: the points are collinear (in either pose) and the rotation about their line
  // is undetermined.
  if (singular(1) <= options.collinearity_tolerance * singular(0))
    return degenerate(n, fmt::format("{} points, all (nearly) collinear", n));

  // Eq. A.10 with the reflection guard: R = V diag(1, 1, det(V U^T)) U^T.
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  Eigen::Vector3d diagonal(1.0, 1.0, (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  RigidFitResult result;
  result.motion.rotation = V * diagonal.asDiagonal() * U.transpose();
  result.motion.translation = centroid_target - result.motion.rotation * centroid;  // Eq. A.7
  result.valid = true;
  result.n_points = n;
  double sum = 0.0;
  for (int i : indices)
    sum += (result.motion.apply(source.row(i).transpose()) - target.row(i).transpose()).squaredNorm();
  result.rms = std::sqrt(sum / n);
  return result;
}

RigidFitResult fit_rigid_motion(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                                const RigidFitOptions& options) {
  std::vector<int> all(static_cast<size_t>(source.rows()));
  std::iota(all.begin(), all.end(), 0);
  return fit_rigid_motion(source, target, all, options);
}

Eigen::MatrixX3d apply_rigid_motion(const RigidMotion& motion, const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d moved = (V * motion.rotation.transpose()).rowwise() + motion.translation.transpose();
  return moved;
}

double rms_distance(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b, std::span<const int> indices) {
  if (a.rows() != b.rows())
    throw InvalidInputError(fmt::format("rms_distance: {} rows vs {} rows", a.rows(), b.rows()));
  double sum = 0.0;
  if (indices.empty()) {
    if (a.rows() == 0) return 0.0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) sum += (a.row(i) - b.row(i)).squaredNorm();
    return std::sqrt(sum / static_cast<double>(a.rows()));
  }
  for (int i : indices) sum += (a.row(i) - b.row(i)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(indices.size()));
}

}  // namespace polyskel::registration
