// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/result_picture.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "polyskel/core/error.h"
#include "polyskel/polycut/labeling.h"
#include "polyskel/render/text_overlay.h"

namespace polyskel::render {

namespace {

constexpr Rgb8 kPoseColors[2] = {{235, 135, 45}, {70, 125, 215}};
constexpr Rgb8 kPlainColor = {200, 200, 205};
constexpr Rgb8 kSkeletonMeshColor = {150, 175, 210};
constexpr Rgb8 kInvertedColor = {110, 0, 20};
constexpr Rgb8 kInk = {20, 20, 20};

Rgb8 to_rgb(const std::array<unsigned char, 3>& c) { return {c[0], c[1], c[2]}; }

int closest_axis_label(const TriMesh& mesh, int f) {
  const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
  const Vec3 n = (b - a).cross(c - a);
  Eigen::Index axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return 2 * static_cast<int>(axis) + (n(axis) < 0.0 ? 1 : 0);
}

struct Decorations {
  std::vector<LegendEntry> legend;
  std::vector<std::string> notes;  // lines under the title
  bool quality_bar = false;
};

Scene build_scene(const PictureContent& content, const PictureOptions& options, Decorations& deco) {
  Scene scene;
  const bool overlay = content.surfaces.size() == 2 && !content.surfaces[0].labels && !content.surfaces[1].labels &&
                       !content.surfaces[0].labels_from_normals && !content.surfaces[1].labels_from_normals;
  const double opacity = content.skeleton ? options.mesh_opacity_under_skeleton : 1.0;
  std::array<bool, polycut::kNumLabels> used{};
  for (std::size_t k = 0; k < content.surfaces.size(); ++k) {
    const auto& s = content.surfaces[k];
    MeshLayer layer;
    layer.mesh = s.mesh;
    layer.opacity = opacity;
    layer.name = overlay ? fmt::format("pose {}", k + 1) : "mesh";
    if (s.labels || s.labels_from_normals) {
      if (s.labels && s.labels->size() != s.mesh.n_faces())
        throw InvalidInputError(fmt::format("picture: {} labels for {} faces of {}", s.labels->size(),
                                            s.mesh.n_faces(), s.name));
      layer.name = s.labels_from_normals ? "polycube" : "labels";
      layer.face_colors.resize(static_cast<std::size_t>(s.mesh.n_faces()));
      layer.face_groups.resize(layer.face_colors.size());
      for (int f = 0; f < s.mesh.n_faces(); ++f) {
        const int l = s.labels ? (*s.labels)(f) : closest_axis_label(s.mesh, f);
        if (l < 0 || l >= polycut::kNumLabels)
          throw InvalidInputError(fmt::format("picture: label {} of face {} is outside [0, 5]", l, f));
        used[static_cast<std::size_t>(l)] = true;
        layer.face_colors[static_cast<std::size_t>(f)] = to_rgb(polycut::label_color(l));
        layer.face_groups[static_cast<std::size_t>(f)] = l;
      }
    } else if (overlay) {
      layer.color = kPoseColors[k];
      deco.legend.push_back({kPoseColors[k], fmt::format("{}", s.name)});
    } else {
      layer.color = content.skeleton ? kSkeletonMeshColor : kPlainColor;
    }
    deco.notes.push_back(fmt::format("{}: {} triangles", s.name, s.mesh.n_faces()));
    scene.meshes.push_back(std::move(layer));
  }
  for (int l = 0; l < polycut::kNumLabels; ++l)
    if (used[static_cast<std::size_t>(l)]) deco.legend.push_back({to_rgb(polycut::label_color(l)), polycut::label_name(l)});
  if (content.volume) {
    const auto& v = *content.volume;
    MeshLayer layer;
    layer.mesh = v.boundary.surface;
    layer.face_groups = v.boundary.polygon;
    layer.opacity = opacity;
    const bool hexes = v.cell_quality.size() > 0;
    layer.name = hexes ? "hex mesh" : "tet mesh";
    if (hexes) {
      layer.face_colors.reserve(v.boundary.cell.size());
      for (int c : v.boundary.cell) {
        const double q = v.cell_quality(c);
        layer.face_colors.push_back(q <= 0.0 ? kInvertedColor : quality_color(q));
      }
      deco.quality_bar = true;
      const auto n = v.cell_quality.size();
      const double mean = v.cell_quality.mean();
      const auto inverted = (v.cell_quality.array() <= 0.0).count();
      deco.notes.push_back(fmt::format("{}: {} hexes, {} boundary quads", v.name, n, v.boundary.surface.n_faces() / 2));
      deco.notes.push_back(fmt::format("scaled jacobian min {:.3f} mean {:.3f}, {} inverted", v.cell_quality.minCoeff(),
                                       mean, inverted));
      if (inverted > 0) deco.legend.push_back({kInvertedColor, "inverted (sj <= 0)"});
    } else {
      layer.color = kPlainColor;
      deco.notes.push_back(fmt::format("{}: {} boundary triangles", v.name, v.boundary.surface.n_faces()));
    }
    scene.meshes.push_back(std::move(layer));
  }
  if (content.skeleton) {
    SkeletonLayer sk = *content.skeleton;
    if (sk.name.empty()) sk.name = "skeleton";
    deco.notes.push_back(fmt::format("skeleton: {} nodes, {} edges", sk.nodes.rows(), sk.edges.size()));
    deco.legend.push_back({sk.edge_color, "skeleton"});
    deco.legend.push_back({sk.node_color, fmt::format("nodes ({:.0f}% of ball radius)", 100.0 * sk.node_scale)});
    scene.skeletons.push_back(std::move(sk));
  }
  if (scene.meshes.empty() && scene.skeletons.empty()) throw InvalidInputError("picture: nothing to draw");
  if (overlay) {
    scene.coincident_tolerance = options.coincident_rel * scene_bounds(scene).diagonal();
    deco.legend.push_back({scene.coincident_color, fmt::format("coincide (< {:g}% diag)", 100.0 * options.coincident_rel)});
  }
  return scene;
}

Rgb8 quality_color_of(double t) { return quality_color(t); }

}  // namespace

void PictureOptions::validate() const {
  if (size < 64 || size > 8192) throw InvalidInputError(fmt::format("picture size must be in [64, 8192] (got {})", size));
  if (supersampling < 1 || supersampling > 4) throw InvalidInputError("picture supersampling must be in [1, 4]");
  if (!(coincident_rel > 0.0)) throw InvalidInputError("picture coincident_rel must be > 0");
  if (!(mesh_opacity_under_skeleton > 0.0 && mesh_opacity_under_skeleton <= 1.0))
    throw InvalidInputError("picture mesh opacity must be in (0, 1]");
  if (!grid) {
    const auto& names = view_names();
    if (std::find(names.begin(), names.end(), view) == names.end())
      throw InvalidInputError(fmt::format("unknown view '{}' (front, side, top, iso, auto)", view));
  }
}

Rgb8 quality_color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // red (0) -> orange -> yellow (0.5) -> green (1)
  const std::array<std::array<double, 3>, 3> stops = {{{215, 40, 40}, {245, 215, 50}, {40, 170, 75}}};
  const double u = t < 0.5 ? 2.0 * t : 2.0 * t - 1.0;
  const auto& a = stops[t < 0.5 ? 0 : 1];
  const auto& b = stops[t < 0.5 ? 1 : 2];
  Rgb8 c;
  for (std::size_t i = 0; i < 3; ++i) c[i] = static_cast<std::uint8_t>(std::lround((1.0 - u) * a[i] + u * b[i]));
  return c;
}

Scene picture_scene(const PictureContent& content, const PictureOptions& options) {
  options.validate();
  Decorations unused;
  return build_scene(content, options, unused);
}

RgbImage render_picture(const PictureContent& content, const PictureOptions& options) {
  options.validate();
  Decorations deco;
  const Scene scene = build_scene(content, options, deco);
  const Eigen::MatrixX3d points = scene_points(scene);
  ShadingOptions shading;
  shading.supersampling = options.supersampling;
  const int n = options.size;
  const int scale = std::max(1, n / 512);
  RgbImage image(n, n, shading.background);
  const std::vector<std::string> views =
      options.grid ? std::vector<std::string>{"front", "side", "top", "iso"} : std::vector<std::string>{options.view};
  const int tiles = options.grid ? 2 : 1;
  const int tile = n / tiles;

  // Title and notes top left; legend and colour bar top right, or under the text when the two
  // would meet. The tiles of the top row leave all of it its own band, so that nothing is drawn
  // over the model (the colour bar is shortened to fit rather than the band grown past a third
  // of a tile).
  int text_h = 0, text_right = 0;
  if (!content.title.empty()) {
    text_right = text_size(content.title, scale + 1).first;
    text_h += 12 * (scale + 1);
  }
  for (const auto& note : deco.notes) {
    text_right = std::max(text_right, text_size(note, scale).first);
    text_h += 10 * scale;
  }
  int legend_w = 0;
  for (const auto& e : deco.legend) legend_w = std::max(legend_w, text_size(e.caption, scale).first);
  legend_w += 20 * scale;
  const bool below = text_right + 6 * scale + legend_w + 12 * scale > n;
  const int margin = 6 * scale;
  const int legend_h = deco.legend.empty() ? 0 : legend_height(deco.legend, scale) + margin;
  const int text_block = text_h > 0 ? text_h + 8 * scale : 0;
  const int max_band = tile / 3;
  const int bar_space = std::max(0, max_band - margin - (below ? text_block + legend_h : legend_h));
  const int bar_h = deco.quality_bar ? std::max(n / 16, std::min(n / 10, bar_space - color_bar_box_height(0, scale)))
                                     : 0;
  const int decoration_h = legend_h + (deco.quality_bar ? color_bar_box_height(bar_h, scale) : 0);
  int text_band = below ? text_block + decoration_h : std::max(text_block, margin + decoration_h);
  text_band = std::min(text_band, max_band);

  for (std::size_t k = 0; k < views.size(); ++k) {
    const int tx = static_cast<int>(k) % tiles * tile, ty = static_cast<int>(k) / tiles * tile;
    const int top = ty == 0 ? text_band : 0;
    const OrthoCamera camera = view_camera(views[k], points, tile, tile - top);
    const RgbImage part = render_scene(scene, camera, shading);
    for (int y = 0; y < tile - top; ++y)
      for (int x = 0; x < tile; ++x) image(tx + x, ty + top + y) = part(x, y);
    if (options.grid) {
      fill_rect(image, tx, ty, tile, 1, {170, 170, 170});
      fill_rect(image, tx, ty, 1, tile, {170, 170, 170});
      const auto [w, h] = text_size(views[k], scale);
      draw_text(image, tx + tile - w - 6 * scale, ty + tile - h - 4 * scale, views[k], {90, 90, 90}, scale);
    } else {
      const auto [w, h] = text_size(views[k] + " view", scale);
      draw_text(image, n - w - 6 * scale, n - h - 4 * scale, views[k] + " view", {90, 90, 90}, scale);
    }
  }
  if (text_h > 0) fill_rect(image, 2 * scale, 2 * scale, text_right + 8 * scale, text_h + 4 * scale, {255, 255, 255}, 0.85);
  int y = margin;
  if (!content.title.empty()) {
    draw_text(image, margin, y, content.title, kInk, scale + 1);
    y += 12 * (scale + 1);
  }
  for (const auto& note : deco.notes) {
    draw_text(image, margin, y, note, {70, 70, 70}, scale);
    y += 10 * scale;
  }
  int lx = below ? margin : n - legend_w - margin, ly = below ? y + 4 * scale : margin;
  if (!deco.legend.empty()) ly += draw_legend(image, lx, ly, deco.legend, scale) + margin;
  if (deco.quality_bar) draw_color_bar(image, below ? lx : n - 80 * scale, ly, bar_h, 0.0, 1.0, "SJ", &quality_color_of, scale);
  return image;
}

void write_picture(const std::filesystem::path& path, const PictureContent& content, const PictureOptions& options) {
  write_png(path, render_picture(content, options));
}

}  // namespace polyskel::render
