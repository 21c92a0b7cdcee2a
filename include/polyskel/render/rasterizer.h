// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// A deterministic CPU triangle rasterizer for orthographic cameras: coverage (binary
/// silhouettes), nearest depth and face index (z-buffer, for shaded pictures) and the
/// per-pixel layer count Phi.
///
/// References: thesis §5.1.1 (silhouettes of any triangle set: open meshes, non-manifold
/// meshes and soups render the same way) and §5.2.1 (Phi, "the number of points projected
/// over a pixel", there obtained with the OpenGL stencil buffer set to GL_INCR).
///
/// Sampling: a pixel is covered by a triangle when its centre is inside the triangle's
/// projection. Vertex positions are snapped to 1/256 pixel and the edge functions are
/// evaluated exactly in integers with a top-left fill rule, so a pixel centre on an edge
/// shared by two triangles is counted once: Phi is exact on closed meshes (every pixel inside
/// a closed surface's projection gets an even count, 2 for a convex body). Triangles seen
/// edge-on cover nothing. Vertices are clamped to +-2^20 pixels around the image.
///
/// Parallelism: rows are split into bands rendered with TBB; every per-pixel operation is
/// order-independent (OR, +1, depth minimum with ties to the lowest face index), so the output
/// does not depend on the number of threads.

#include <cstdint>
#include <memory>
#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/render/camera.h"
#include "polyskel/render/image.h"

namespace polyskel::render {

/// Which buffers rasterize() fills.
struct RasterOptions {
  bool coverage = true;      ///< binary silhouette
  bool layer_count = false;  ///< Phi: number of triangles covering each pixel centre (§5.2.1)
  bool depth = false;        ///< nearest depth (and face index)
};

/// The buffers asked for in RasterOptions (the others are left empty).
struct RasterBuffers {
  MaskImage coverage;  ///< 1 where at least one triangle covers the pixel centre
  LayerImage layers;   ///< Phi, saturating at 65535
  FloatImage depth;    ///< nearest depth (+inf where nothing), see OrthoCamera::depth
  IndexImage face;     ///< index of the nearest face (-1 where nothing)
};

/// Rasterizes the faces of `mesh` seen by `camera`.
/// @pre mesh.F indexes rows of mesh.V. @throws InvalidInputError otherwise, or when the
/// camera has a non-positive size.
RasterBuffers rasterize(const TriMesh& mesh, const OrthoCamera& camera,
                        const RasterOptions& options = {});

/// The faces of a mesh projected, set up and binned by image rows once, so that any band of
/// rows can then be rasterized on its own (render_scene draws supersampled pictures band by
/// band, so that its buffers stay small). Same sampling and fill rule as rasterize(); a band
/// gets exactly the depths and faces of those rows of rasterize()'s buffers. Cheap to copy.
class BinnedTriangles {
 public:
  /// @throws InvalidInputError as rasterize() does.
  BinnedTriangles(const TriMesh& mesh, const OrthoCamera& camera);
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  /// Nearest depth and face index of rows [row_begin, row_end) (clipped to the image) into
  /// row-major buffers of width() columns whose first row is row_begin, which the caller has
  /// filled with +inf and -1 (or the values of meshes drawn before). Serial; bands are
  /// independent, so callers parallelise over them.
  void depth_rows(int row_begin, int row_end, float* depth, std::int32_t* face) const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

/// Binary silhouette of the triangles (any triangle set: open, non-manifold, soups).
/// `closed_oriented`: the caller knows the mesh is closed, edge-manifold and consistently
/// oriented. Then the triangles of positive projected area alone give the same silhouette at
/// half the work: the top-left rule decides a pixel centre on an edge as if the centre were
/// moved by a fixed infinitesimal offset, and a ray through a point in general position crosses
/// a closed oriented surface as often inwards as outwards, so every covered pixel is covered by
/// triangles of both orientations.
MaskImage render_silhouette(const TriMesh& mesh, const OrthoCamera& camera, bool closed_oriented = false);

/// Per-pixel layer count Phi of the triangles (exact for closed meshes, see above).
LayerImage render_layer_count(const TriMesh& mesh, const OrthoCamera& camera);

/// Every surface crossing of every pixel's ray: the depths (see OrthoCamera::depth) of all
/// triangles covering the pixel centre, sorted ascending (the depth-peeling generalisation of
/// Phi: layers.size() == Phi). Useful for solid voxelisation by parity on closed meshes.
std::vector<std::vector<float>> render_depth_layers(const TriMesh& mesh, const OrthoCamera& camera);

}  // namespace polyskel::render
