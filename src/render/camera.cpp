// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/camera.h"

#include <fmt/format.h>

#include <cmath>

#include "polyskel/core/error.h"

namespace polyskel::render {

namespace {

void check_image(double pixel_size, int width, int height) {
  if (!(pixel_size > 0.0) || !std::isfinite(pixel_size))
    throw InvalidInputError(fmt::format("camera pixel size must be positive (got {})", pixel_size));
  if (width <= 0 || height <= 0)
    throw InvalidInputError(fmt::format("camera image size must be positive (got {} x {})", width, height));
}

}  // namespace

OrthoCamera from_frame(const Vec3& right, const Vec3& up, const Vec3& center, double pixel_size,
                       int width, int height) {
  check_image(pixel_size, width, height);
  constexpr double kTolerance = 1e-6;  // frames come from normalised doubles
  if (std::abs(right.norm() - 1.0) > kTolerance || std::abs(up.norm() - 1.0) > kTolerance ||
      std::abs(right.dot(up)) > kTolerance)
    throw InvalidInputError("camera frame: right and up must be orthonormal");
  OrthoCamera camera;
  camera.rotation.row(0) = right.transpose();
  camera.rotation.row(1) = up.transpose();
  camera.rotation.row(2) = right.cross(up).transpose();
  camera.center = center;
  camera.pixel_size = pixel_size;
  camera.width = width;
  camera.height = height;
  return camera;
}

OrthoCamera look_along(const Vec3& direction, const Vec3& up_hint, const Vec3& center,
                       double pixel_size, int width, int height) {
  const double n = direction.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw InvalidInputError("camera direction must be non-zero");
  const Vec3 view = direction / n;
  const Vec3 back = -view;
  // Project the hint on the image plane; fall back to the world axis least aligned with the view.
  Vec3 up = up_hint - up_hint.dot(back) * back;
  if (up.norm() < 1e-9 * std::max(1.0, up_hint.norm())) {
    Eigen::Index axis = 0;
    back.cwiseAbs().minCoeff(&axis);
    const Vec3 e = Vec3::Unit(axis);
    up = e - e.dot(back) * back;
  }
  up.normalize();
  const Vec3 right = up.cross(back).normalized();
  return from_frame(right, up, center, pixel_size, width, height);
}

OrthoCamera fit_to_points(const OrthoCamera& camera, const Eigen::MatrixX3d& points, double margin) {
  if (points.rows() == 0) throw InvalidInputError("fit_to_points: empty point set");
  if (!(margin >= 0.0 && margin <= 0.45))
    throw InvalidInputError(fmt::format("fit_to_points: margin must be in [0, 0.45] (got {})", margin));
  check_image(1.0, camera.width, camera.height);
  const Eigen::MatrixX3d local = points * camera.rotation.transpose();  // rows: R p
  const Eigen::RowVector3d lo = local.colwise().minCoeff();
  const Eigen::RowVector3d hi = local.colwise().maxCoeff();
  const Eigen::RowVector3d mid = 0.5 * (lo + hi);
  OrthoCamera fitted = camera;
  fitted.center = camera.rotation.transpose() * mid.transpose();
  const double usable = 1.0 - 2.0 * margin;
  const double sx = (hi.x() - lo.x()) / (usable * camera.width);
  const double sy = (hi.y() - lo.y()) / (usable * camera.height);
  fitted.pixel_size = std::max({sx, sy, 1e-300});
  if (std::max(sx, sy) <= 0.0) fitted.pixel_size = 1.0;  // a single point: any scale works
  return fitted;
}

}  // namespace polyskel::render
