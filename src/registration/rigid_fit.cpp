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

/// The fit of Eq. A.6-A.10 with a weight per correspondence: weight(k) is the weight of
/// indices[k]. With unit weights every sum below is the unweighted one, operation for
/// operation (x * 1.0 == x, sum / n == sum of ones), so both public fits share this code.
template <class Weight>
RigidFitResult fit_weighted(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                            std::span<const int> indices, Weight&& weight, const RigidFitOptions& options) {
  options.validate();
  if (source.rows() != target.rows())
    throw InvalidInputError(fmt::format("rigid fit: {} source points but {} target points",
                                        source.rows(), target.rows()));
  for (int i : indices)
    if (i < 0 || i >= source.rows())
      throw InvalidInputError(fmt::format("rigid fit: index {} out of range [0,{})", i, source.rows()));
  const int n = static_cast<int>(indices.size());
  if (n < 3) return degenerate(n, fmt::format("{} point(s): a rigid fit needs 3 non-collinear points", n));

  // Eq. A.8: (weighted) centroids; Eq. A.9: centred vectors. Two passes keep the covariance
  // accurate far from the origin (the 1e-9 recovery test depends on it).
  Vec3 centroid = Vec3::Zero(), centroid_target = Vec3::Zero();
  double total_weight = 0.0;
  for (size_t k = 0; k < indices.size(); ++k) {
    const double w = weight(k);
    centroid += w * source.row(indices[k]).transpose();
    centroid_target += w * target.row(indices[k]).transpose();
    total_weight += w;
  }
  if (!(total_weight > 0.0) || !std::isfinite(total_weight))
    return degenerate(n, "the weights do not sum to a positive number");
  centroid /= total_weight;
  centroid_target /= total_weight;
  if (!centroid.allFinite() || !centroid_target.allFinite())
    return degenerate(n, "non-finite coordinates");
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // X W Y^T of Eq. A.10
  for (size_t k = 0; k < indices.size(); ++k)
    covariance += weight(k) * (source.row(indices[k]).transpose() - centroid) *
                  (target.row(indices[k]).transpose() - centroid_target).transpose();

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
  for (size_t k = 0; k < indices.size(); ++k)
    sum += weight(k) * (result.motion.apply(source.row(indices[k]).transpose()) -
                        target.row(indices[k]).transpose()).squaredNorm();
  result.rms = std::sqrt(sum / total_weight);
  return result;
}

}  // namespace

RigidFitResult fit_rigid_motion(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                                std::span<const int> indices, const RigidFitOptions& options) {
  return fit_weighted(source, target, indices, [](size_t) { return 1.0; }, options);
}

RigidFitResult fit_rigid_motion_weighted(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                                         std::span<const int> indices, std::span<const double> weights,
                                         const RigidFitOptions& options) {
  if (weights.size() != indices.size())
    throw InvalidInputError(fmt::format("rigid fit: {} weights for {} points", weights.size(), indices.size()));
  for (double w : weights)
    if (!(w >= 0.0 && std::isfinite(w))) throw InvalidInputError(fmt::format("rigid fit: weight {} is not >= 0", w));
  return fit_weighted(source, target, indices, [&](size_t k) { return weights[k]; }, options);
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
