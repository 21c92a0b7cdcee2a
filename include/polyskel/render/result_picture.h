// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Pictures of polyskel's results, as `polyskel render` and every subcommand's `--png` draw
/// them: a shaded mesh; a mesh coloured by a PolyCube labelling (the six classic colours of
/// polycut::label_color, with their legend); a PolyCube (faces coloured by their closest
/// axis); a hex mesh boundary coloured by scaled Jacobian (with a colour bar and min/mean);
/// a curve-skeleton over its translucent mesh (nodes sized by radius); two poses overlaid
/// (where they coincide in grey, elsewhere in each pose's colour). One view, or four views
/// (front, side, top, iso) in a 2 x 2 grid.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "polyskel/core/types.h"
#include "polyskel/render/shading.h"
#include "polyskel/render/volume_surface.h"

namespace polyskel::render {

/// What to draw. Everything is optional, but something must be given.
struct PictureContent {
  struct Surface {
    std::string name;
    TriMesh mesh;
    std::optional<Eigen::VectorXi> labels;  ///< one label in [0, 6) per face
    bool labels_from_normals = false;       ///< colour each face by its normal's closest axis (PolyCubes)
  };
  std::vector<Surface> surfaces;  ///< two surfaces without labels are drawn as overlaid poses
  struct Volume {
    std::string name;
    VolumeBoundary boundary;
    Eigen::VectorXd cell_quality;  ///< per cell scaled Jacobian (hexes); empty: plain colour
  };
  std::optional<Volume> volume;
  std::optional<SkeletonLayer> skeleton;  ///< drawn over the surfaces, which become translucent
  std::string title;                      ///< top-left caption (e.g. the input file)
};

struct PictureOptions {
  std::string view = "auto";  ///< see view_camera(); ignored with grid
  int size = 1024;            ///< picture width and height in pixels
  bool grid = false;          ///< front, side, top and iso views in a 2 x 2 grid
  int supersampling = 2;      ///< samples per pixel side (anti-aliasing), 1..4
  /// Two poses "coincide" where their depths differ by less than this fraction of the
  /// bounding-box diagonal.
  double coincident_rel = 0.01;
  double mesh_opacity_under_skeleton = 0.3;  ///< opacity of the surfaces when a skeleton is drawn
  void validate() const;                     ///< @throws InvalidInputError
};

/// Scaled-Jacobian colour map: t in [0, 1] (t = SJ; negative values use t = 0) from red through
/// yellow to green.
Rgb8 quality_color(double t);

/// The scene PictureContent describes (layers named "mesh", "labels", "pose 1", "pose 2",
/// "polycube", "hex mesh", "tet mesh", "skeleton"); also what the glTF export writes.
/// @throws InvalidInputError for an empty content or wrong label counts.
Scene picture_scene(const PictureContent& content, const PictureOptions& options = {});

/// Renders the picture. @throws InvalidInputError
RgbImage render_picture(const PictureContent& content, const PictureOptions& options = {});

/// render_picture() written as a PNG (atomically). @throws InvalidInputError, IoError
void write_picture(const std::filesystem::path& path, const PictureContent& content,
                   const PictureOptions& options = {});

}  // namespace polyskel::render
