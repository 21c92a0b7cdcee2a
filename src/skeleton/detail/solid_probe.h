// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the skeleton module: an inside test for the solid bounded by a triangle mesh,
// used by the accurate skeleton to keep the curves it adds (occlusion gaps, joins, bridges)
// inside the shape.

#include <array>
#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/render/camera.h"

namespace polyskel::skeleton::detail {

/// Surface crossings along the pixel columns of three orthographic images, one along each of
/// three orthonormal axes. A point is inside when an odd number of crossings of its column lie
/// in front of it; the three images vote (a hole in the surface or a column grazing a face
/// flips one vote, not the answer). Resolution: one pixel = the shape's extent / `resolution`.
class SolidProbe {
 public:
  /// @throws InvalidInputError for a mesh without faces.
  SolidProbe(const TriMesh& mesh, const Eigen::Matrix3d& axes, int resolution);

  [[nodiscard]] bool inside(const Vec3& p) const;
  /// Fraction of the samples of segment a-b (half a pixel apart, ends included) inside.
  [[nodiscard]] double inside_fraction(const Vec3& a, const Vec3& b) const;
  [[nodiscard]] double pixel_size() const { return pixel_; }

 private:
  struct Columns {
    render::OrthoCamera camera;
    std::vector<int> start;     // pixel i's crossings: depth[start[i] .. start[i + 1])
    std::vector<float> depth;   // sorted per pixel
  };
  [[nodiscard]] bool odd_in_front(const Columns& c, const Vec3& p) const;
  std::array<Columns, 3> views_;
  double pixel_ = 1.0;
};

}  // namespace polyskel::skeleton::detail
