// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Silhouettes of point clouds: every point is splatted as a small disc, then a morphological
/// closing whose structuring element follows the point density fills the gaps between
/// neighbouring projected samples (thesis §5.1.5, "Skeletonization of raw point clouds":
/// "the size of the structural element must be chosen as a function of the density of the
/// cloud"). Normals are not needed.

#include <optional>

#include "polyskel/core/types.h"
#include "polyskel/render/camera.h"
#include "polyskel/render/image.h"

namespace polyskel::render {

struct PointSilhouetteOptions {
  /// Sample spacing in world units; when unset it is estimated with estimate_point_spacing().
  std::optional<double> spacing;
  /// Splat radius, in units of the sample spacing (a disc of radius 0.5 spacing touches its
  /// neighbours on a regular sampling). Clamped to at least half a pixel.
  double splat_radius_factor = 0.5;
  /// Radius of the disc used for the morphological closing, in units of the sample spacing:
  /// a closing of radius rho fills gaps narrower than 2 rho, so 1.0 fills holes up to twice the
  /// typical spacing, the usual irregularity of scans. (§5.1.5 gives no value.)
  double closing_radius_factor = 1.0;
  void validate() const;  ///< @throws InvalidInputError
};

/// Typical sample step: the median distance to the 6th nearest neighbour divided by sqrt(2),
/// which is the grid step of a regular sampling and 1/sqrt(density) of a random one (more
/// robust than the nearest-neighbour distance, which halves on random samplings).
/// Deterministic: at most 20000 points are probed, evenly spread over the input order. @throws InvalidInputError for < 2 points
/// or when all points coincide.
double estimate_point_spacing(const Eigen::MatrixX3d& points);

/// Splats discs of radius `radius_px` pixels (no closing).
MaskImage splat_points(const Eigen::MatrixX3d& points, const OrthoCamera& camera, double radius_px);

/// Splatting followed by the density-driven closing. @throws InvalidInputError
MaskImage render_point_silhouette(const Eigen::MatrixX3d& points, const OrthoCamera& camera,
                                  const PointSilhouetteOptions& options = {});

/// Morphological closing of a binary image with a disc of radius `radius_px` (dilation then
/// erosion; pixels outside the image count as background).
MaskImage close_mask(const MaskImage& mask, int radius_px);

/// Morphological dilation of a binary image with a disc of radius `radius_px`.
MaskImage dilate_mask(const MaskImage& mask, int radius_px);

}  // namespace polyskel::render
