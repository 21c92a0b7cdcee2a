// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Smoothed Local Symmetry (SLS) of a silhouette's occluding contours and the two filters of
/// the accurate perceptual skeleton (thesis §3.1.3, §4.2.1, §5.2.1; [BA84], [LS13a]).
///
/// SLS (§3.1.3): for boundary points a, b and u = (b - a) / |b - a|, the midpoint (a + b) / 2
/// is a symmetry point when the angle between u and the outward normal at a equals the angle
/// between u and the inward normal at b. With unit normals n_a, n_b of the same orientation
/// this is (n_a + n_b) . (b - a) = 0, the root we look for along the contour.
///
/// Filters:
/// - locally unique (Eq. 4.4): the chord ab meets no other SLS point;
/// - occlusion-free (Eq. 4.3): Phi(q) <= 2 for every q on ab (Phi: layer count, §5.2.1).
///
/// Discretisation (deviations, all needed on pixel contours):
/// - contours are the boundary pixel centres (OpenCV findContours), smoothed by a Gaussian
///   along the curve; normals come from the smoothed tangent;
/// - only chords that face both normals within `max_chord_angle_deg` and whose half length is
///   at most DT(p) / cos(max_chord_angle_deg) + 1 px are SLS pairs (the region of support of a
///   symmetry of a generalized cone of slope up to that angle). Without this limit every pair of
///   points of a circular arc is symmetric and nothing is locally unique;
/// - in Eq. 4.4 an SLS point q "meets" the chord when its pixel lies on the chord farther
///   than `same_point_px` from p and its thickness is at least
///   `competitor_thickness_ratio` DT(p) (thin SLS points are boundary noise, not an alternative
///   axis);
/// - in Eq. 4.3 the chord's ends within `phi_margin_px` of a and b are not tested (a
///   noisy surface folds over itself right at the occluding contour).

#include <vector>

#include <Eigen/Core>

#include "polyskel/render/image.h"

namespace polyskel::skeleton {

struct ContourSymmetryOptions {
  double smoothing_px = 1.5;           ///< Gaussian sigma along the contour (pixels)
  double max_chord_angle_deg = 40.0;   ///< chord vs both inward normals (region of support)
  double same_point_px = 2.5;          ///< Eq. 4.4: SLS pixels this close to p are p itself
  double competitor_thickness_ratio = 0.5;  ///< Eq. 4.4: ignore SLS points thinner than this x DT(p)
  int max_layers = 2;                  ///< Eq. 4.3: Phi <= 2 along the chord
  double phi_margin_px = 1.5;          ///< Eq. 4.3: untested chord ends
  double min_thickness_px = 1.5;       ///< symmetry points closer than this to the boundary are dropped
  void validate() const;               ///< @throws InvalidInputError
};

/// One SLS point with its contact points and filter results.
struct SymmetryPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< (a + b) / 2, image coordinates (pixel centres at +0.5)
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  ///< contact points on the smoothed contour
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  ///< unit local symmetry axis direction, perpendicular to n_a - n_b
  double thickness_px = 0.0;    ///< distance transform at `position` (§5.2.4)
  bool unique = false;          ///< Eq. 4.4
  bool occlusion_free = false;  ///< Eq. 4.3
};

struct ContourSymmetry {
  std::vector<SymmetryPoint> points;  ///< every SLS point found (filters in the flags)
  int contour_points = 0;             ///< contour samples used
  [[nodiscard]] std::size_t count_kept() const;  ///< points both unique and occlusion-free
};

/// SLS of the contours of `mask` with both filters. `layers` is Phi for the same pixels; pass
/// an empty image to skip Eq. 4.3 (every point then counts as occlusion-free).
/// @throws InvalidInputError for an empty mask or mismatched sizes.
ContourSymmetry contour_symmetry(const render::MaskImage& mask, const render::LayerImage& layers,
                                 const ContourSymmetryOptions& options = {});

}  // namespace polyskel::skeleton
