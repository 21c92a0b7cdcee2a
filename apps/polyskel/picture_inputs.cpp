// SPDX-License-Identifier: GPL-3.0-or-later
#include "picture_inputs.h"

#include <algorithm>
#include <cctype>

#include "command.h"
#include "polyskel/core/error.h"
#include "polyskel/io/volume_io.h"
#include "polyskel/render/gltf_export.h"
#include "polyskel/render/volume_surface.h"

namespace polyskel::cli {

namespace fs = std::filesystem;

render::SkeletonLayer skeleton_layer(const skeleton::SkeletonGraph& graph) {
  render::SkeletonLayer layer;
  layer.name = "skeleton";
  layer.nodes = graph.nodes;
  layer.radius = graph.radius;
  layer.edges = graph.edges;
  return layer;
}

void add_picture_input(render::PictureContent& content, const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string name = path.filename().string();
  if (ext == ".mesh" || ext == ".vtk") {
    const io::VolumeMesh volume = ext == ".mesh" ? io::read_medit(path) : io::read_vtk(path);
    render::PictureContent::Volume v;
    v.name = name;
    if (volume.H.rows() > 0) {
      const HexMesh hexes{volume.V, volume.H};
      v.boundary = render::hex_boundary(hexes);
      v.cell_quality = render::hex_scaled_jacobians(hexes);
    } else if (volume.T.rows() > 0) {
      v.boundary = render::tet_boundary(TetMesh{volume.V, volume.T});
    } else {
      TriMesh surface;
      surface.V = volume.V;
      surface.F = volume.triangles;
      if (surface.n_faces() == 0) throw IoError(path.string(), "no hexahedra, tetrahedra or triangles to draw");
      content.surfaces.push_back({name, surface, std::nullopt, false});
      return;
    }
    content.volume = std::move(v);
    return;
  }
  content.surfaces.push_back({name, read_input_mesh(path), std::nullopt, false});
}

void write_result_files(const fs::path& stem, const render::PictureContent& content, bool png, bool glb) {
  if (png) render::write_picture(fs::path(stem).concat(".png"), content);
  if (glb) render::write_glb(fs::path(stem).concat(".glb"), render::picture_scene(content));
}

}  // namespace polyskel::cli
