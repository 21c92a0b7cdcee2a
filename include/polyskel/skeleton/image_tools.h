// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// 2D tools on binary silhouettes: exact Euclidean distance transform with its feature
/// transform, a distance-transform-based medial axis, and contours.
///
/// References: thesis §5.1.1 ("for each binary silhouette a Distance Transform based medial
/// axis [SdB94] is computed; the DT value ... approximates the local thickness");
/// [SdB94] G. Sanniti di Baja, "Well-shaped, stable and reversible skeletons from the
/// (3,4)-distance transform", J. Visual Communication and Image Representation 5(1), 1994;
/// exact EDT after P. Felzenszwalb, D. Huttenlocher, "Distance transforms of sampled
/// functions", Theory of Computing 8, 2012; the medial-axis test after W. Hesselink,
/// J. Roerdink, "Euclidean skeletons of digital image and volume data in linear time by the
/// integer medial axis transform", IEEE TPAMI 30(12), 2008.
///
/// Deviation from [SdB94]: instead of (3,4)-chamfer distances and a pruned, thinned set of
/// centres of maximal discs, we use the exact EDT and keep the pixels where the nearest
/// boundary point jumps across the shape (the "integer medial axis"), with a pruning rule on
/// the angle the two boundary points subtend, which plays the role of [SdB94]'s pruning.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "polyskel/render/image.h"

namespace polyskel::skeleton {

/// Exact Euclidean distance transform of a binary mask.
struct DistanceField {
  render::FloatImage distance;  ///< distance from each pixel centre to the nearest background
                                ///< pixel centre (0 on background; pixels outside the image
                                ///< count as background)
  render::Image<std::int32_t> nearest_x;  ///< column of that background pixel (may be -1 or width)
  render::Image<std::int32_t> nearest_y;  ///< row of that background pixel (may be -1 or height)
};

/// @throws InvalidInputError for an empty image.
DistanceField distance_transform(const render::MaskImage& mask);

struct MedialAxisOptions {
  /// Minimum distance (pixels) between the two boundary points a medial pixel separates;
  /// shorter jumps are boundary staircase aliasing, not symmetry.
  double min_chord_px = 3.0;
  /// Minimum angle (degrees) between the directions from a medial pixel to its two boundary
  /// points: a chord shorter than 2 d sin(angle / 2) (d: the distance) is a bump of the
  /// boundary seen from far away, pruned as [SdB94] prunes short peripheral branches.
  double min_angle_deg = 90.0;
  void validate() const;  ///< @throws InvalidInputError
};

/// Medial-axis pixels of `mask` (1 = medial). @pre field = distance_transform(mask).
render::MaskImage medial_axis(const render::MaskImage& mask, const DistanceField& field,
                              const MedialAxisOptions& options = {});

/// Fills the holes of the foreground (4-connected background components that do not touch the
/// image border) of at most `max_area` pixels, returning the number of holes filled. Holes
/// smaller than the scale a silhouette is read at (a voxel of the voting grid, the gaps between
/// splatted samples of a point cloud, pinholes left by noisy triangles) would each grow a ring
/// of medial axis and a tunnel in the visual hull that the shape does not have.
int fill_small_holes(render::MaskImage& mask, std::int64_t max_area);

/// The mask's boundary smoothed at scale `sigma_px`: Gaussian blur of the 0/1 image, threshold at
/// 1/2. Removes protrusions and dents narrower than about a sigma and rounds corners within it;
/// straight or gently curved boundaries stay in place. sigma_px <= 0 returns the mask.
render::MaskImage smooth_mask(const render::MaskImage& mask, double sigma_px);

/// Roughness of the mask's boundary at scale `sigma_px`: the pixels smooth_mask(mask, sigma_px)
/// changes, per boundary pixel (foreground pixels with a 4-neighbour in the background), i.e. the
/// mean distance in pixels the boundary moves when smoothed. A digitised smooth contour moves
/// only at corners and staircase steps; a boundary with spikes narrower than sigma moves by about
/// their mean height. 0 for an empty mask.
double boundary_roughness(const render::MaskImage& mask, double sigma_px);

/// A closed boundary curve of the mask (pixel centres, in order).
struct Contour {
  std::vector<Eigen::Vector2d> points;  ///< (x + 0.5, y + 0.5) of boundary pixels
  bool hole = false;                    ///< inner boundary of a hole
  int parent = -1;                      ///< for holes: index of the enclosing outer contour
};

/// Outer boundaries and holes of the foreground (8-connected foreground).
std::vector<Contour> find_contours(const render::MaskImage& mask);

}  // namespace polyskel::skeleton
