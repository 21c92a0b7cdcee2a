// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Shaded pictures of scenes made of triangle meshes (per-face colours, opaque or
/// translucent) and curve-skeletons (edges as lines, nodes as spheres sized by their radius),
/// drawn with the project's rasterizer (rasterizer.h: nearest depth and face index per pixel).
///
/// Shading is flat Lambert with a head light (the light comes from over the viewer's left
/// shoulder, so faces facing the viewer are brightest) and an ambient term; both sides of a
/// face are lit alike, so open meshes and inconsistent orientations still read. Outlines are
/// drawn where the depth jumps (silhouettes, occluding contours) and where the face group
/// changes (chart boundaries of a labelling, quad edges of a hex mesh boundary).
///
/// Compositing order: opaque meshes (one shared z-buffer; with `coincident_tolerance` set,
/// pixels where two opaque meshes lie within that depth of each other take `coincident_color`,
/// which shows where two poses agree), then skeletons (z-tested against the opaque meshes), then
/// translucent meshes, whose nearest surface is blended over whatever lies behind it.
///
/// Parallelism: rows are processed with TBB; the result does not depend on the thread count.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/render/camera.h"
#include "polyskel/render/png_io.h"

namespace polyskel::render {

/// A triangle mesh to draw.
struct MeshLayer {
  std::string name;                ///< layer name (glTF node name, legend caption)
  TriMesh mesh;
  Rgb8 color = {200, 200, 205};    ///< colour of every face when face_colors is empty
  std::vector<Rgb8> face_colors;   ///< optional, one per face
  std::vector<int> face_groups;    ///< optional, one per face: outlines where neighbours differ
  double opacity = 1.0;            ///< 1 opaque; in (0, 1): translucent (nearest surface blended)
};

/// A curve-skeleton to draw (the fields of skeleton::SkeletonGraph, copied so the renderer
/// does not depend on the skeleton module).
struct SkeletonLayer {
  std::string name;                       ///< layer name (glTF node name)
  Eigen::MatrixX3d nodes;                 ///< #N x 3
  Eigen::VectorXd radius;                 ///< #N maximal-ball radii (<= 0 or empty: unknown)
  std::vector<std::array<int, 2>> edges;  ///< node index pairs
  Rgb8 edge_color = {150, 20, 30};
  Rgb8 node_color = {245, 150, 30};
  double line_width_px = 3.0;   ///< full edge width in pixels of the final image
  double node_scale = 0.15;     ///< sphere radius = node_scale * maximal-ball radius
  double min_node_px = 2.0;     ///< spheres never smaller than this radius (pixels); also for unknown radii
};

struct Scene {
  std::vector<MeshLayer> meshes;
  std::vector<SkeletonLayer> skeletons;
  /// When set (world units), opaque pixels where another opaque mesh lies within this depth
  /// are drawn in coincident_color (the agreement of two aligned poses).
  std::optional<double> coincident_tolerance;
  Rgb8 coincident_color = {190, 190, 190};
};

struct ShadingOptions {
  Rgb8 background = {255, 255, 255};
  double ambient = 0.3;        ///< share of the light that does not depend on the normal, in [0, 1]
  bool outlines = true;        ///< dark lines at depth jumps and face-group changes
  /// Depth jump drawn as an outline, as a fraction of the scene's bounding-box diagonal.
  double outline_depth_rel = 0.02;
  double outline_darkening = 0.55;  ///< outline colour = this x the pixel colour
  int supersampling = 1;       ///< render s x s samples per pixel and average them (1..4)
  void validate() const;       ///< @throws InvalidInputError
};

/// The bounding box of everything in the scene. @throws InvalidInputError for an empty scene.
BoundingBox scene_bounds(const Scene& scene);

/// All vertex and node positions of the scene, as rows (for fit_to_points).
Eigen::MatrixX3d scene_points(const Scene& scene);

/// Renders `scene` through `camera` into a camera.width x camera.height picture.
/// @throws InvalidInputError for bad options, a bad camera, or colour/group arrays whose size
/// is not the face count.
RgbImage render_scene(const Scene& scene, const OrthoCamera& camera, const ShadingOptions& options = {});

/// Named views: "front" looks along -Z with +Y up, "side" along -X, "top" along -Y with -Z up,
/// "iso" along (-1,-1,-1), "auto" along the scene's least-spread principal axis tilted by
/// 20 degrees (the largest silhouette with some depth). The camera is fitted to the points with
/// a 5% margin. @throws InvalidInputError for an unknown name or no points.
OrthoCamera view_camera(const std::string& view, const Eigen::MatrixX3d& points, int width, int height);

/// The names view_camera() accepts.
const std::vector<std::string>& view_names();

}  // namespace polyskel::render
