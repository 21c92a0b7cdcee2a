// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Orthographic (affine) cameras, the only projection the perceptual skeleton methods need
/// (thesis §5.1.2, Eq. 5.1: affine cameras give rectified image pairs by construction).
///
/// Camera frame: `right`, `up` and `back = right x up` (right-handed); the camera looks along
/// -back. A world point p has camera coordinates c = R (p - center) with R's rows
/// (right, up, back); it lands on image position u = c.x / pixel_size + width / 2 (columns grow
/// to the right) and v = height / 2 - c.y / pixel_size (rows grow downwards, row 0 on top),
/// at depth -c.z (smaller = nearer the viewer).

#include <Eigen/Core>

#include "polyskel/core/types.h"

namespace polyskel::render {

struct OrthoCamera {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< rows: right, up, back (orthonormal)
  Vec3 center = Vec3::Zero();  ///< world point seen at the image centre
  double pixel_size = 1.0;     ///< world units per pixel (> 0)
  int width = 512;             ///< image columns
  int height = 512;            ///< image rows

  [[nodiscard]] Vec3 right() const { return rotation.row(0).transpose(); }
  [[nodiscard]] Vec3 up() const { return rotation.row(1).transpose(); }
  [[nodiscard]] Vec3 back() const { return rotation.row(2).transpose(); }
  /// The viewing direction (-back).
  [[nodiscard]] Vec3 view_direction() const { return -back(); }

  /// Continuous image position (u, v) of a world point.
  [[nodiscard]] Eigen::Vector2d project(const Vec3& p) const {
    const Vec3 c = rotation * (p - center);
    return {c.x() / pixel_size + 0.5 * width, 0.5 * height - c.y() / pixel_size};
  }
  /// Depth of a world point along the viewing direction (relative to `center`).
  [[nodiscard]] double depth(const Vec3& p) const { return -back().dot(p - center); }
  /// The world point at image position (u, v) and depth `d`.
  [[nodiscard]] Vec3 unproject(double u, double v, double d) const {
    const Vec3 c((u - 0.5 * width) * pixel_size, (0.5 * height - v) * pixel_size, -d);
    return center + rotation.transpose() * c;
  }
};

/// A camera looking along `direction` with image up as close as possible to `up_hint`
/// (any vector not parallel to `direction`; a fallback is chosen when it is).
/// @throws InvalidInputError for a zero direction, a non-positive pixel size or image size.
OrthoCamera look_along(const Vec3& direction, const Vec3& up_hint, const Vec3& center,
                       double pixel_size, int width, int height);

/// A camera from an explicit frame: `right` and `up` must be orthonormal.
/// @throws InvalidInputError when they are not (tolerance 1e-6).
OrthoCamera from_frame(const Vec3& right, const Vec3& up, const Vec3& center, double pixel_size,
                       int width, int height);

/// Re-centres and scales `camera` (keeping its orientation and image size) so that all points
/// project inside the image with a border of `margin` (a fraction of the image, e.g. 0.05).
/// @throws InvalidInputError for an empty point set or a margin outside [0, 0.45].
OrthoCamera fit_to_points(const OrthoCamera& camera, const Eigen::MatrixX3d& points, double margin);

}  // namespace polyskel::render
