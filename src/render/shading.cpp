// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/shading.h"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "polyskel/core/error.h"
#include "polyskel/render/rasterizer.h"

namespace polyskel::render {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::int64_t kBackground = -1;
constexpr double kPi = 3.14159265358979323846;

// Region ids: layer kind and index in the high bits, face group (or node) below, so outlines
// appear between layers, between face groups of one mesh and around every skeleton node.
constexpr std::int64_t region_id(std::int64_t kind, std::int64_t layer, std::int64_t local) {
  return (kind << 56) | (layer << 40) | (local & ((std::int64_t{1} << 40) - 1));
}

// Nearest channel value, halves rounded up, clamped to [0, 255]: what std::lround gives on
// these non-negative values, without the libm call (3 per pixel, 8% of a picture's time).
inline std::uint8_t to_channel(double v) {
  return static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::floor(v + 0.5)), 0, 255));
}

Rgb8 scale_color(Rgb8 c, double k) {
  Rgb8 out;
  for (std::size_t i = 0; i < 3; ++i) out[i] = to_channel(k * c[i]);
  return out;
}

Rgb8 mix(Rgb8 a, Rgb8 b, double t) {
  Rgb8 out;
  for (std::size_t i = 0; i < 3; ++i) out[i] = to_channel((1.0 - t) * a[i] + t * b[i]);
  return out;
}

// Rows [row0, row0 + rows) of the (supersampled) frame: one band and its halo rows.
struct Frame {
  int width = 0, height = 0;  // of the whole frame
  int row0 = 0, rows = 0;     // rows held here
  std::vector<Rgb8> color;
  std::vector<float> depth;
  std::vector<std::int64_t> region;
  std::vector<std::uint8_t> coincident;
  // Scratch of one mesh's raster over the held rows, and of the outline pass.
  std::vector<float> mesh_depth;
  std::vector<std::int32_t> mesh_face;
  std::vector<std::uint8_t> mark;
  std::vector<Rgb8> behind;

  [[nodiscard]] bool holds(int x, int y) const { return x >= 0 && x < width && y >= row0 && y < row0 + rows; }
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y - row0) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
  void reset(int first_row, int n_rows, Rgb8 background) {
    row0 = first_row;
    rows = n_rows;
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(n_rows);
    color.assign(n, background);
    depth.assign(n, std::numeric_limits<float>::infinity());
    region.assign(n, -1);
    coincident.assign(n, 0);
  }
  // The faces of `raster` over the held rows into mesh_depth / mesh_face.
  void rasterize(const BinnedTriangles& raster) {
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(rows);
    mesh_depth.assign(n, std::numeric_limits<float>::infinity());
    mesh_face.assign(n, -1);
    raster.depth_rows(row0, row0 + rows, mesh_depth.data(), mesh_face.data());
  }
  // Face of the last rasterized mesh at (x, y); -1 outside the held rows or the frame.
  [[nodiscard]] std::int32_t mesh_face_at(int x, int y) const { return holds(x, y) ? mesh_face[index(x, y)] : -1; }
};

// A mesh layer ready to draw in bands: its binned triangles and face normals.
struct PreparedMesh {
  const MeshLayer* layer = nullptr;
  int index = 0;
  BinnedTriangles raster;
  std::vector<Eigen::Vector3f> normals;
};

void check_layer(const MeshLayer& layer, std::size_t k) {
  const auto n = static_cast<std::size_t>(layer.mesh.n_faces());
  if (!layer.face_colors.empty() && layer.face_colors.size() != n)
    throw InvalidInputError(fmt::format("render_scene: mesh {} has {} faces but {} face colours", k, n,
                                        layer.face_colors.size()));
  if (!layer.face_groups.empty() && layer.face_groups.size() != n)
    throw InvalidInputError(fmt::format("render_scene: mesh {} has {} faces but {} face groups", k, n,
                                        layer.face_groups.size()));
  if (!(layer.opacity > 0.0 && layer.opacity <= 1.0))
    throw InvalidInputError(fmt::format("render_scene: mesh {} opacity must be in (0, 1]", k));
}

std::vector<Eigen::Vector3f> face_normals(const TriMesh& mesh) {
  std::vector<Eigen::Vector3f> normals(static_cast<std::size_t>(mesh.n_faces()));
  tbb::parallel_for(tbb::blocked_range<int>(0, mesh.n_faces(), 4096), [&](const auto& range) {
    for (int f = range.begin(); f < range.end(); ++f) {
      const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      normals[static_cast<std::size_t>(f)] = len > 0.0 ? Eigen::Vector3f((n / len).cast<float>()) : Eigen::Vector3f::Zero();
    }
  });
  return normals;
}

// Intensity of a face with unit normal n under the head light l (two-sided Lambert).
inline double lambert(const Eigen::Vector3f& n, const Eigen::Vector3f& l, double ambient) {
  return ambient + (1.0 - ambient) * std::abs(static_cast<double>(n.dot(l)));
}

void draw_opaque_mesh(const PreparedMesh& mesh, const Eigen::Vector3f& light, const ShadingOptions& options,
                      std::optional<float> tolerance, Frame& frame) {
  const MeshLayer& layer = *mesh.layer;
  frame.rasterize(mesh.raster);
  for (int y = frame.row0; y < frame.row0 + frame.rows; ++y)
    for (int x = 0; x < frame.width; ++x) {
      const std::size_t i = frame.index(x, y);
      const int f = frame.mesh_face[i];
      if (f < 0) continue;
      const float d = frame.mesh_depth[i];
      const std::int64_t old_region = frame.region[i];
      const bool other_mesh = old_region != kBackground && (old_region >> 56) == 0;
      if (tolerance && other_mesh && std::abs(d - frame.depth[i]) <= *tolerance) frame.coincident[i] = 1;
      if (!(d < frame.depth[i])) continue;
      const auto fs = static_cast<std::size_t>(f);
      const Rgb8 base = layer.face_colors.empty() ? layer.color : layer.face_colors[fs];
      frame.depth[i] = d;
      frame.color[i] = scale_color(base, lambert(mesh.normals[fs], light, options.ambient));
      frame.region[i] = region_id(0, mesh.index, layer.face_groups.empty() ? 0 : layer.face_groups[fs]);
    }
}

// Blends the translucent mesh over rows [y0, y1) (inside the held rows; the halo rows around
// them are read for the mesh's own silhouette).
void draw_translucent_mesh(const PreparedMesh& mesh, const Eigen::Vector3f& light, const ShadingOptions& options,
                           int outline_step, int y0, int y1, Frame& frame) {
  const MeshLayer& layer = *mesh.layer;
  frame.rasterize(mesh.raster);
  frame.behind = frame.color;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < frame.width; ++x) {
      const std::size_t i = frame.index(x, y);
      const int f = frame.mesh_face[i];
      if (f < 0 || !(frame.mesh_depth[i] < frame.depth[i])) continue;
      const auto fs = static_cast<std::size_t>(f);
      const Rgb8 base = layer.face_colors.empty() ? layer.color : layer.face_colors[fs];
      Rgb8 shaded = scale_color(base, lambert(mesh.normals[fs], light, options.ambient));
      double alpha = layer.opacity;
      if (options.outlines) {
        // The translucent shape's own silhouette, so it still reads over the background.
        const int s = outline_step;
        const bool edge = frame.mesh_face_at(x + s, y) < 0 || frame.mesh_face_at(x - s, y) < 0 ||
                          frame.mesh_face_at(x, y + s) < 0 || frame.mesh_face_at(x, y - s) < 0;
        if (edge) {
          shaded = scale_color(shaded, options.outline_darkening);
          alpha = std::max(alpha, 0.7);
        }
      }
      frame.color[i] = mix(frame.behind[i], shaded, alpha);
    }
}

void draw_skeleton(const SkeletonLayer& layer, int k, const OrthoCamera& camera, const Eigen::Vector3f& light_cam,
                   const ShadingOptions& options, double pixel_scale, Frame& frame) {
  const int n = static_cast<int>(layer.nodes.rows());
  std::vector<Eigen::Vector2d> uv(static_cast<std::size_t>(n));
  std::vector<double> depth(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) {
    const Vec3 p = layer.nodes.row(v).transpose();
    uv[static_cast<std::size_t>(v)] = camera.project(p);
    depth[static_cast<std::size_t>(v)] = camera.depth(p);
  }
  const double ps = camera.pixel_size;
  const auto write = [&](int x, int y, double d, Rgb8 c, std::int64_t region) {
    if (!frame.holds(x, y)) return;
    const std::size_t i = frame.index(x, y);
    const auto df = static_cast<float>(d);
    if (df < frame.depth[i]) {
      frame.depth[i] = df;
      frame.color[i] = c;
      frame.region[i] = region;
    }
  };
  // Edges: flat-shaded capsules of constant pixel width, depth interpolated along the edge and
  // pulled towards the viewer by their half width so that they win against the spheres' flanks.
  const double hw = 0.5 * layer.line_width_px * pixel_scale;
  for (const auto& e : layer.edges) {
    if (e[0] < 0 || e[1] < 0 || e[0] >= n || e[1] >= n) continue;
    const Eigen::Vector2d a = uv[static_cast<std::size_t>(e[0])], b = uv[static_cast<std::size_t>(e[1])];
    const double da = depth[static_cast<std::size_t>(e[0])], db = depth[static_cast<std::size_t>(e[1])];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const int x0 = static_cast<int>(std::floor(std::min(a.x(), b.x()) - hw)),
              x1 = static_cast<int>(std::ceil(std::max(a.x(), b.x()) + hw));
    const int y0 = static_cast<int>(std::floor(std::min(a.y(), b.y()) - hw)),
              y1 = static_cast<int>(std::ceil(std::max(a.y(), b.y()) + hw));
    if (x1 < 0 || y1 < frame.row0 || x0 >= frame.width || y0 >= frame.row0 + frame.rows) continue;
    for (int y = std::max(frame.row0, y0); y <= std::min(frame.row0 + frame.rows - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(frame.width - 1, x1); ++x) {
        const Eigen::Vector2d p(x + 0.5, y + 0.5);
        const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const double dist = (p - (a + t * ab)).norm();
        if (dist > hw) continue;
        const double shade = 0.75 + 0.25 * std::sqrt(std::max(0.0, 1.0 - (dist / hw) * (dist / hw)));
        write(x, y, (1.0 - t) * da + t * db - hw * ps, scale_color(layer.edge_color, shade), region_id(1, k, 0));
      }
  }
  // Nodes: shaded sphere impostors.
  for (int v = 0; v < n; ++v) {
    const double r = layer.radius.size() == n ? layer.radius(v) : 0.0;
    const double rad = std::max(layer.min_node_px * pixel_scale, r > 0.0 ? layer.node_scale * r / ps : 0.0);
    const Eigen::Vector2d c = uv[static_cast<std::size_t>(v)];
    if (c.y() + rad < frame.row0 - 1 || c.y() - rad > frame.row0 + frame.rows + 1) continue;
    for (int y = std::max(frame.row0, static_cast<int>(std::floor(c.y() - rad)));
         y <= std::min(frame.row0 + frame.rows - 1, static_cast<int>(std::ceil(c.y() + rad))); ++y)
      for (int x = static_cast<int>(std::floor(c.x() - rad)); x <= static_cast<int>(std::ceil(c.x() + rad)); ++x) {
        const double dx = (x + 0.5 - c.x()) / rad, dy = (y + 0.5 - c.y()) / rad;
        const double q = dx * dx + dy * dy;
        if (q > 1.0) continue;
        const double h = std::sqrt(1.0 - q);
        const Eigen::Vector3f normal(static_cast<float>(dx), static_cast<float>(-dy), static_cast<float>(h));
        const double shade = options.ambient + (1.0 - options.ambient) * std::max(0.0f, normal.dot(light_cam));
        write(x, y, depth[static_cast<std::size_t>(v)] - h * rad * ps - hw * ps, scale_color(layer.node_color, shade),
              region_id(2, k, 0));
      }
  }
}

// Outlines of rows [y0, y1) (inside the held rows; neighbours up to `step` rows away are read).
void draw_outlines(const ShadingOptions& options, float jump, int step, int y0, int y1, Frame& frame) {
  frame.mark.assign(frame.color.size(), 0);
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < frame.width; ++x) {
      const std::size_t i = frame.index(x, y);
      const std::int64_t r = frame.region[i];
      if (r == kBackground) continue;
      const float d = frame.depth[i];
      const int nx[4] = {x + step, x - step, x, x};
      const int ny[4] = {y, y, y + step, y - step};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= frame.width || ny[k] >= frame.height) continue;
        const std::size_t j = frame.index(nx[k], ny[k]);
        const std::int64_t rn = frame.region[j];
        // Silhouette: the foreground side. Depth jump: the nearer side. Group change at
        // similar depth: the side with the larger id (one line, not two).
        if (rn == kBackground || frame.depth[j] - d > jump || (rn != r && r > rn && std::abs(frame.depth[j] - d) <= jump)) {
          frame.mark[i] = 1;
          break;
        }
      }
    }
  for (std::size_t i = 0; i < frame.mark.size(); ++i)
    if (frame.mark[i]) frame.color[i] = scale_color(frame.color[i], options.outline_darkening);
}

}  // namespace

void ShadingOptions::validate() const {
  if (!(ambient >= 0.0 && ambient <= 1.0)) throw InvalidInputError("shading: ambient must be in [0, 1]");
  if (!(outline_depth_rel > 0.0)) throw InvalidInputError("shading: outline_depth_rel must be > 0");
  if (!(outline_darkening >= 0.0 && outline_darkening <= 1.0))
    throw InvalidInputError("shading: outline_darkening must be in [0, 1]");
  if (supersampling < 1 || supersampling > 4) throw InvalidInputError("shading: supersampling must be in [1, 4]");
}

Eigen::MatrixX3d scene_points(const Scene& scene) {
  Eigen::Index n = 0;
  for (const auto& m : scene.meshes) n += m.mesh.V.rows();
  for (const auto& s : scene.skeletons) n += s.nodes.rows();
  Eigen::MatrixX3d points(n, 3);
  Eigen::Index row = 0;
  for (const auto& m : scene.meshes) {
    points.middleRows(row, m.mesh.V.rows()) = m.mesh.V;
    row += m.mesh.V.rows();
  }
  for (const auto& s : scene.skeletons) {
    points.middleRows(row, s.nodes.rows()) = s.nodes;
    row += s.nodes.rows();
  }
  return points;
}

BoundingBox scene_bounds(const Scene& scene) {
  const Eigen::MatrixX3d points = scene_points(scene);
  if (points.rows() == 0) throw InvalidInputError("render_scene: empty scene");
  BoundingBox box;
  box.min = points.colwise().minCoeff().transpose();
  box.max = points.colwise().maxCoeff().transpose();
  return box;
}

RgbImage render_scene(const Scene& scene, const OrthoCamera& camera, const ShadingOptions& options) {
  options.validate();
  for (std::size_t k = 0; k < scene.meshes.size(); ++k) check_layer(scene.meshes[k], k);
  if (camera.width <= 0 || camera.height <= 0 || !(camera.pixel_size > 0.0))
    throw InvalidInputError("render_scene: bad camera");
  const int s = options.supersampling;
  OrthoCamera cam = camera;
  cam.width = camera.width * s;
  cam.height = camera.height * s;
  cam.pixel_size = camera.pixel_size / s;

  const Eigen::Vector3f light_cam = Eigen::Vector3f(-0.35f, 0.45f, 1.0f).normalized();
  const Eigen::Vector3f light = cam.rotation.cast<float>().transpose() * light_cam;
  const bool any = !scene.meshes.empty() || !scene.skeletons.empty();
  const double diagonal = any ? std::max(scene_bounds(scene).diagonal(), 1e-300) : 1.0;
  std::optional<float> tolerance;
  if (scene.coincident_tolerance) tolerance = static_cast<float>(*scene.coincident_tolerance);
  const float outline_jump = static_cast<float>(options.outline_depth_rel * diagonal);

  std::vector<PreparedMesh> meshes;
  for (std::size_t k = 0; k < scene.meshes.size(); ++k)
    meshes.push_back({&scene.meshes[k], static_cast<int>(k), BinnedTriangles(scene.meshes[k].mesh, cam),
                      face_normals(scene.meshes[k].mesh)});

  // The supersampled frame is drawn in bands of kBandRows output rows (plus `s` halo rows on
  // each side, read by the outline passes), each band from its own small buffers, and averaged
  // down at once: a whole 2048 x 2048 frame would be ~100 MB of fresh buffers, whose page
  // faults and memory traffic cost more than the drawing (profile in docs/render.md). Every
  // pixel gets the same value as with one whole frame, whatever the band or thread count.
  constexpr int kBandRows = 16;
  const int n_bands = (camera.height + kBandRows - 1) / kBandRows;
  RgbImage image(camera.width, camera.height, options.background);
  tbb::enumerable_thread_specific<Frame> frames([&] {
    Frame f;
    f.width = cam.width;
    f.height = cam.height;
    return f;
  });
  tbb::parallel_for(tbb::blocked_range<int>(0, n_bands, 1), [&](const auto& range) {
    Frame& frame = frames.local();
    for (int band = range.begin(); band < range.end(); ++band) {
      const int y0 = band * kBandRows * s, y1 = std::min(cam.height, (band + 1) * kBandRows * s);
      const int first = std::max(0, y0 - s), last = std::min(cam.height, y1 + s);
      frame.reset(first, last - first, options.background);
      for (const auto& mesh : meshes)
        if (mesh.layer->opacity >= 1.0) draw_opaque_mesh(mesh, light, options, tolerance, frame);
      if (tolerance) {
        for (std::size_t i = 0; i < frame.color.size(); ++i)
          if (frame.coincident[i]) {
            // Keep the shading of the nearest surface, replace its hue.
            const Rgb8 c = frame.color[i];
            const double lum = (0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]) / 255.0;
            frame.color[i] = scale_color(scene.coincident_color, std::min(1.0, 1.25 * lum / 0.75));
            frame.region[i] = region_id(0, 255, 0);
          }
      }
      for (std::size_t k = 0; k < scene.skeletons.size(); ++k)
        draw_skeleton(scene.skeletons[k], static_cast<int>(k), cam, light_cam, options, s, frame);
      if (options.outlines) draw_outlines(options, outline_jump, s, y0, y1, frame);
      for (const auto& mesh : meshes)
        if (mesh.layer->opacity < 1.0) draw_translucent_mesh(mesh, light, options, s, y0, y1, frame);
      // Average the s x s samples of every output pixel of the band.
      const int area = s * s;
      for (int y = y0 / s; y < y1 / s; ++y)
        for (int x = 0; x < camera.width; ++x) {
          int sum[3] = {0, 0, 0};
          for (int sy = 0; sy < s; ++sy)
            for (int sx = 0; sx < s; ++sx) {
              const Rgb8& c = frame.color[frame.index(x * s + sx, y * s + sy)];
              for (int ch = 0; ch < 3; ++ch) sum[ch] += c[static_cast<std::size_t>(ch)];
            }
          image(x, y) = Rgb8{static_cast<std::uint8_t>((sum[0] + area / 2) / area),
                             static_cast<std::uint8_t>((sum[1] + area / 2) / area),
                             static_cast<std::uint8_t>((sum[2] + area / 2) / area)};
        }
    }
  });
  return image;
}

const std::vector<std::string>& view_names() {
  static const std::vector<std::string> kNames = {"front", "side", "top", "iso", "auto"};
  return kNames;
}

OrthoCamera view_camera(const std::string& view, const Eigen::MatrixX3d& points, int width, int height) {
  if (points.rows() == 0) throw InvalidInputError("view_camera: nothing to look at");
  Vec3 direction, up(0.0, 1.0, 0.0);
  if (view == "front") {
    direction = Vec3(0.0, 0.0, -1.0);
  } else if (view == "side") {
    direction = Vec3(-1.0, 0.0, 0.0);
  } else if (view == "top") {
    direction = Vec3(0.0, -1.0, 0.0);
    up = Vec3(0.0, 0.0, -1.0);
  } else if (view == "iso") {
    direction = Vec3(-1.0, -1.0, -1.0);
  } else if (view == "auto") {
    // Principal axes of (at most 50000 evenly picked) points.
    const Eigen::Index n = points.rows(), step = std::max<Eigen::Index>(1, n / 50000);
    Vec3 mean = Vec3::Zero();
    Eigen::Index count = 0;
    for (Eigen::Index i = 0; i < n; i += step, ++count) mean += points.row(i).transpose();
    mean /= static_cast<double>(count);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (Eigen::Index i = 0; i < n; i += step) {
      const Vec3 d = points.row(i).transpose() - mean;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Vec3 least = eig.eigenvectors().col(0), most = eig.eigenvectors().col(2);
    // Deterministic signs: look from the +X+Y+Z side, as the iso view does.
    if (least.sum() > 0.0) least = -least;
    if (most.sum() < 0.0) most = -most;
    // Tilt towards the viewer's up (world +Y when it is not the view axis) by 20 degrees.
    up = std::abs(least.y()) < 0.9 ? Vec3(0.0, 1.0, 0.0) : most;
    const Vec3 tilt_axis = least.cross(up).normalized();
    const double a = 20.0 * kPi / 180.0;
    direction = Eigen::AngleAxisd(a, tilt_axis) * least;
    // Also turn 25 degrees about the up axis, so that flat front faces show their sides.
    direction = Eigen::AngleAxisd(25.0 * kPi / 180.0, up) * direction;
  } else {
    throw InvalidInputError(fmt::format("unknown view '{}' (front, side, top, iso, auto)", view));
  }
  const BoundingBox box{points.colwise().minCoeff().transpose(), points.colwise().maxCoeff().transpose()};
  const OrthoCamera start = look_along(direction, up, box.center(), 1.0, width, height);
  return fit_to_points(start, points, 0.05);
}

}  // namespace polyskel::render
