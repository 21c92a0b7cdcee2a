// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the skeleton module: the silhouettes and sheet counts (Phi, thesis §5.2.1) of the
// views of one rectified rotation sequence (accurate skeleton, §5.2), from the mesh's planar
// cross-sections at the image rows.
//
// Why: every camera of a rotation sequence has the same up axis, centre, pixel size and image
// size, so image row y sees the same plane up . (p - centre) = (H/2 - y - 1/2) pixels in every
// view, and a pixel's ray crosses the surface exactly where it crosses that row's
// cross-section. The mesh is cut once per sequence; a view is then a 1D pass over the
// cross-section segments (two dot products per end point), with no per-view triangle
// projection, setup or binning and no per-pixel lists.
//
// Sampling (the rules of a rasterizer, applied in 1D): a vertex is above a row's plane when its
// height is >= the plane's, a triangle is cut when it has vertices on both sides, and the cut
// point of an edge is computed from the edge's lower-indexed vertex, so the two triangles of an
// edge share the point bit for bit. A segment covers the pixel centres in [u_min, u_max): a
// centre on a point shared by two segments is counted once when the section goes through it and
// 0 or 2 times at a turning point. Crossings of a closed surface thus come in pairs.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "polyskel/core/types.h"
#include "polyskel/render/camera.h"
#include "polyskel/render/image.h"

namespace polyskel::skeleton::detail {

class RowSlices {
 public:
  /// Cuts `mesh` by the row planes of `camera` (any camera of the sequence).
  /// @throws InvalidInputError for a face index out of range.
  RowSlices(const TriMesh& mesh, const render::OrthoCamera& camera);

  struct View {
    render::MaskImage coverage;  ///< 1 where the pixel centre's ray crosses the surface
    render::LayerImage sheets;   ///< Phi: crossings, those closer than merge_px in depth counted once
  };
  /// Coverage and sheet count seen by `camera`, which must share the slicing camera's up axis,
  /// centre, pixel size and image size. @throws InvalidInputError when it does not.
  [[nodiscard]] View render(const render::OrthoCamera& camera, double merge_px) const;

  /// Every crossing of every pixel's ray, sorted by depth (world units, OrthoCamera::depth):
  /// pixel i's are depth[start[i] .. start[i + 1]). Same camera requirement as render().
  struct Crossings {
    std::vector<int> start;
    std::vector<float> depth;
  };
  [[nodiscard]] Crossings crossings(const render::OrthoCamera& camera) const;

  [[nodiscard]] std::size_t segment_count() const { return segments_.size(); }

 private:
  void check_camera(const render::OrthoCamera& camera) const;
  // Calls column(x, y, first, last) for every pixel with crossings, rows top to bottom, with
  // its crossing depths (pixels, ascending) in [first, last).
  template <class ColumnFn>
  void for_each_column(const render::OrthoCamera& camera, ColumnFn&& column) const;

  struct Segment {
    Eigen::Vector2f a, b;  // end points relative to the centre, in pixels, (f, g) components
  };
  render::OrthoCamera slicing_;
  Vec3 f_, g_;  // in-plane axes (up, f, g orthonormal)
  std::vector<int> row_start_;  // row y's segments: segments_[row_start_[y] .. row_start_[y + 1])
  std::vector<Segment> segments_;
};

}  // namespace polyskel::skeleton::detail
