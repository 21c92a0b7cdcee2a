// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/naive_skeleton.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>

#include "detail/shape_parts.h"
#include "detail/surface_noise.h"
#include "detail/voxel_topology.h"
#include "polyskel/core/error.h"
#include "polyskel/core/log.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/render/camera.h"
#include "polyskel/render/point_splatting.h"
#include "polyskel/render/rasterizer.h"

namespace polyskel::skeleton {

using render::MaskImage;
using render::OrthoCamera;

void NaiveSkeletonOptions::validate() const {
  const auto fail = [](const std::string& what) { throw InvalidInputError("naive skeleton: " + what); };
  if (resolution < 32 || resolution > 8192) fail(fmt::format("resolution must be in [32, 8192] (got {})", resolution));
  if (grid < 8 || grid > 1024) fail(fmt::format("grid must be in [8, 1024] (got {})", grid));
  if (hemisphere_subdivisions < 0 || hemisphere_subdivisions > 4)
    fail(fmt::format("hemisphere_subdivisions must be in [0, 4] (got {})", hemisphere_subdivisions));
  if (!(margin >= 0.0 && margin <= 0.4)) fail(fmt::format("margin must be in [0, 0.4] (got {})", margin));
  if (pca_resolution < 16 || pca_resolution > 8192)
    fail(fmt::format("pca_resolution must be in [16, 8192] (got {})", pca_resolution));
  if (mesh_closing_px < 0 || mesh_closing_px > 64) fail(fmt::format("mesh_closing_px must be in [0, 64] (got {})", mesh_closing_px));
  if (min_views < 1 || min_views > 1000) fail(fmt::format("min_views must be in [1, 1000] (got {})", min_views));
  if (!(zone_scale > 0.0 && zone_scale <= 10.0)) fail(fmt::format("zone_scale must be in (0, 10] (got {})", zone_scale));
  if (!(silhouette_smoothing >= 0.0 && silhouette_smoothing <= 10.0))
    fail(fmt::format("silhouette_smoothing must be in [0, 10] (got {})", silhouette_smoothing));
  if (!(noise_ratio >= 0.0 && noise_ratio <= 1.0)) fail(fmt::format("noise_ratio must be in [0, 1] (got {})", noise_ratio));
  if (!(noise_min_roughness >= 0.0 && noise_min_roughness <= 10.0))
    fail(fmt::format("noise_min_roughness must be in [0, 10] (got {})", noise_min_roughness));
  if (!(noise_smoothing >= 0.0 && noise_smoothing <= 10.0))
    fail(fmt::format("noise_smoothing must be in [0, 10] (got {})", noise_smoothing));
  if (!(noise_residual >= 0.0 && noise_residual <= 100.0))
    fail(fmt::format("noise_residual must be in [0, 100] (got {})", noise_residual));
  if (!(noise_prune >= 0.0 && noise_prune <= 100.0)) fail(fmt::format("noise_prune must be in [0, 100] (got {})", noise_prune));
  if (!(hole_scale >= 0.0 && hole_scale <= 100.0)) fail(fmt::format("hole_scale must be in [0, 100] (got {})", hole_scale));
  if (!(min_component_fraction >= 0.0 && min_component_fraction <= 1.0))
    fail(fmt::format("min_component_fraction must be in [0, 1] (got {})", min_component_fraction));
  medial_axis.validate();
  point_silhouette.validate();
  smoothing.validate();
}

std::vector<Vec3> hemisphere_directions(int subdivisions) {
  if (subdivisions < 0 || subdivisions > 6)
    throw InvalidInputError(fmt::format("hemisphere: subdivisions must be in [0, 6] (got {})", subdivisions));
  // Icosahedron with a vertex on +Z: poles and two rings of five at z = +-1/sqrt(5).
  std::vector<Vec3> V{Vec3(0, 0, 1), Vec3(0, 0, -1)};
  const double z = 1.0 / std::sqrt(5.0), rho = 2.0 / std::sqrt(5.0);
  for (int k = 0; k < 5; ++k) V.emplace_back(rho * std::cos(2 * M_PI * k / 5), rho * std::sin(2 * M_PI * k / 5), z);
  for (int k = 0; k < 5; ++k)
    V.emplace_back(rho * std::cos(2 * M_PI * k / 5 + M_PI / 5), rho * std::sin(2 * M_PI * k / 5 + M_PI / 5), -z);
  std::vector<std::array<int, 3>> F;
  for (int k = 0; k < 5; ++k) {
    const int u0 = 2 + k, u1 = 2 + (k + 1) % 5, l0 = 7 + k, l1 = 7 + (k + 1) % 5;
    F.push_back({0, u0, u1});
    F.push_back({u0, l0, u1});
    F.push_back({u1, l0, l1});
    F.push_back({1, l1, l0});
  }
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[static_cast<std::size_t>(a)] + V[static_cast<std::size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& [a, b, c] : F) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.push_back({a, ab, ca});
      next.push_back({ab, b, bc});
      next.push_back({ca, bc, c});
      next.push_back({ab, bc, ca});
    }
    F = std::move(next);
  }
  constexpr double kEps = 1e-9;
  std::vector<Vec3> out;
  for (const Vec3& v : V) {
    const bool upper = v.z() > kEps || (std::abs(v.z()) <= kEps && (v.y() > kEps || (std::abs(v.y()) <= kEps && v.x() > 0)));
    if (upper) out.push_back(v);
  }
  std::sort(out.begin(), out.end(), [](const Vec3& a, const Vec3& b) {
    if (std::abs(a.z() - b.z()) > kEps) return a.z() > b.z();
    return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());
  });
  return out;
}

namespace {

/// Global scales: one pixel and voxel size for every part (so results do not depend on the split).
struct Scales {
  double pixel_size = 1.0;
  double voxel_size = 1.0;
};

Scales model_scales(const TriMesh& shape, const NaiveSkeletonOptions& o) {
  const detail::Frame frame = detail::pca_frame(shape);
  Eigen::MatrixX3d local = (shape.V.rowwise() - frame.origin.transpose()) * frame.axes;
  const Eigen::RowVector3d lo = local.colwise().minCoeff(), hi = local.colwise().maxCoeff();
  const double longest = (hi - lo).maxCoeff();
  const double bounding_radius = local.rowwise().norm().maxCoeff();
  if (!(longest > 0.0)) throw InvalidInputError("naive skeleton: all points coincide");
  Scales s;
  s.voxel_size = longest / o.grid;  // Eq. 5.4: `grid` voxels on the longest side
  s.pixel_size = 2.0 * bounding_radius / (o.resolution * (1.0 - 2.0 * o.margin));
  return s;
}

/// The foreground's bounding box grown by one pixel, clipped to the image. Outside it every
/// pixel is background and farther from any foreground pixel than the background ring inside
/// it, so distances, nearest boundary points, medial pixels and holes computed on the window
/// are those of the whole image: the 2D tools only pay for the window.
struct Window {
  int x = 0, y = 0, width = 0, height = 0;
};

Window foreground_window(const MaskImage& mask) {
  int x0 = mask.width, y0 = mask.height, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height; ++y) {
    const std::uint8_t* row = &mask.pixels[mask.index(0, y)];
    const std::uint8_t* end = row + mask.width;
    const std::uint8_t* first = std::find_if(row, end, [](std::uint8_t v) { return v != 0; });
    if (first == end) continue;
    const auto last = std::find_if(std::make_reverse_iterator(end), std::make_reverse_iterator(first),
                                   [](std::uint8_t v) { return v != 0; });
    x0 = std::min(x0, static_cast<int>(first - row));
    x1 = std::max(x1, static_cast<int>(last.base() - row) - 1);
    y0 = std::min(y0, y);
    y1 = y;
  }
  if (x1 < 0) return {};
  Window w;
  w.x = std::max(0, x0 - 1);
  w.y = std::max(0, y0 - 1);
  w.width = std::min(mask.width - 1, x1 + 1) - w.x + 1;
  w.height = std::min(mask.height - 1, y1 + 1) - w.y + 1;
  return w;
}

MaskImage crop(const MaskImage& mask, const Window& w) {
  MaskImage out(w.width, w.height);
  for (int y = 0; y < w.height; ++y)
    std::copy_n(&mask.pixels[mask.index(w.x, w.y + y)], w.width, &out.pixels[out.index(0, y)]);
  return out;
}

void paste(const MaskImage& part, const Window& w, MaskImage& mask) {
  for (int y = 0; y < w.height; ++y)
    std::copy_n(&part.pixels[part.index(0, y)], w.width, &mask.pixels[mask.index(w.x, w.y + y)]);
}

/// Medial pixels of one silhouette, by row: (column, thickness in pixels).
struct MedialPixels {
  std::vector<int> row_start;  // height + 1
  std::vector<int> column;
  std::vector<float> thickness;
};

struct StereoPair {
  OrthoCamera camera[2];
  MaskImage silhouette[2];
  MedialPixels medial[2];
};

struct Vote {
  Vec3 p;
  double r;
};

class PartSkeletonizer {
 public:
  PartSkeletonizer(const TriMesh& part, const Scales& scales, const NaiveSkeletonOptions& o,
                   NaiveSkeletonStats& stats, StageTimes& times)
      : o_(o), scales_(scales), stats_(stats), times_(times) {
    Timer t;
    points_ = part.n_faces() == 0;
    // The topology report (serial) runs while the part is moved to its PCA frame.
    tbb::parallel_invoke(
        [&] {
          frame_ = detail::pca_frame(part);
          local_.V = (part.V.rowwise() - frame_.origin.transpose()) * frame_.axes;
          local_.F = part.F;
        },
        [&] {
          if (points_) return;
          // A closed manifold part tells its number of tunnels exactly; otherwise the hull's is used.
          const detail::PartTopology topo = detail::part_topology(part);
          genus_ = topo.genus;
          closed_oriented_ = topo.closed_oriented;
        });
    if (points_) {
      spacing_ = o.point_silhouette.spacing ? *o.point_silhouette.spacing : render::estimate_point_spacing(local_.V);
      // §5.1.5: the splats follow the density of the cloud, locally (scans are rarely uniform).
      local_spacing_ = detail::local_point_spacing(local_.V, 6, spacing_);
      for (double& l : local_spacing_) l = std::max(l, spacing_);
    }
    const double radius = local_.V.rowwise().norm().maxCoeff();
    const double side = 2.0 * radius / (scales.pixel_size * (1.0 - 2.0 * o.margin));
    image_size_ = std::clamp(static_cast<int>(std::ceil(side)), 16, o.resolution);
    add_time("alignment", t.seconds());
  }

  SkeletonGraph run(const ProgressCallback& progress) {
    const std::vector<Vec3> directions = hemisphere_directions(o_.hemisphere_subdivisions);
    stats_.views = static_cast<int>(directions.size());
    Timer t;
    std::vector<StereoPair> pairs = stereo_pairs(directions);
    const double prune_slack = denoise(directions, pairs);
    stats_.silhouettes += 2 * static_cast<int>(pairs.size());
    add_time("silhouettes", t.seconds());
    report_progress(progress, "skeleton", 0.3);
    t.reset();
    tbb::parallel_for(std::size_t{0}, 2 * pairs.size(), [&](std::size_t k) {
      StereoPair& p = pairs[k / 2];
      p.medial[k % 2] = medial_pixels(p.silhouette[k % 2]);
    });
    add_time("medial_axes", t.seconds());
    report_progress(progress, "skeleton", 0.5);
    t.reset();
    std::vector<std::vector<Vote>> votes(pairs.size());
    tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) { votes[k] = match_scanlines(pairs[k]); });
    detail::VoxelGrid grid = make_grid();
    accumulate(votes, grid);
    add_time("voting", t.seconds());
    t.reset();
    carve_visual_hull(pairs, grid);
    if (points_ && o_.cloud_solid) carve_outside_samples(grid);
    if (!points_ && o_.carve_solid) carve_outside_solid(grid);
    detail::drop_small_components(grid, o_.min_component_fraction);
    count_voxels(grid);
    add_time("visual_hull", t.seconds());
    report_progress(progress, "skeleton", 0.7);
    detail::TopologyCounts counts;
    StageTimes topo_times;
    detail::TopologyParams params;
    params.zone_scale = o_.zone_scale;
    params.min_views = o_.min_views;
    params.loops = o_.recover_loops;
    params.max_loops = genus_;
    params.hull_radii = o_.hull_radii;
    params.trim_tips = o_.trim_tips;
    params.prune_slack = prune_slack;
    const ViewHoles holes = points_ && o_.cloud_loop_holes ? view_holes(pairs, grid) : ViewHoles{};
    if (points_ && o_.cloud_loop_holes)
      params.loop_holes = [&](const std::vector<Vec3>& loop) { return holes_enclosed(holes, loop); };
    SkeletonGraph g = detail::voxel_skeleton(grid, params, counts, topo_times);
    for (const auto& [name, s] : topo_times) add_time(name, s);
    stats_.tree_nodes += counts.tree_nodes;
    stats_.pruned_branches += counts.pruned_branches;
    stats_.collapsed_branches += counts.collapsed_branches;
    stats_.loops_closed += counts.loops_closed;
    stats_.trimmed_tips += counts.trimmed_tips;
    t.reset();
    g = laplacian_smoothing(g, o_.smoothing);
    for (int i = 0; i < g.n_nodes(); ++i) g.nodes.row(i) = frame_.to_world(g.node(i)).transpose();
    add_time("smoothing", t.seconds());
    return g;
  }

 private:
  void add_time(const std::string& stage, double seconds) {
    for (auto& [name, s] : times_)
      if (name == stage) {
        s += seconds;
        return;
      }
    times_.emplace_back(stage, seconds);
  }

  MaskImage silhouette(const OrthoCamera& camera) const {
    MaskImage mask;
    if (!points_) {
      mask = render::close_mask(render::render_silhouette(local_, camera, closed_oriented_), o_.mesh_closing_px);
      mask = smooth_mask(mask, o_.silhouette_smoothing * scales_.voxel_size / camera.pixel_size);
    } else {
      // Each point splatted with a disc that follows its local spacing, then the closing of
      // §5.1.5 with the typical spacing.
      mask = MaskImage(camera.width, camera.height, 0);
      const double px = camera.pixel_size;
      for (Eigen::Index i = 0; i < local_.V.rows(); ++i) {
        const Eigen::Vector2d uv = camera.project(local_.V.row(i).transpose());
        const double r = std::max(0.5, o_.point_silhouette.splat_radius_factor * local_spacing_[static_cast<std::size_t>(i)] / px);
        const int ir = static_cast<int>(std::ceil(r));
        const int cx = static_cast<int>(std::floor(uv.x())), cy = static_cast<int>(std::floor(uv.y()));
        for (int y = cy - ir; y <= cy + ir; ++y)
          for (int x = cx - ir; x <= cx + ir; ++x) {
            const double dx = x + 0.5 - uv.x(), dy = y + 0.5 - uv.y();
            if (mask.contains(x, y) && dx * dx + dy * dy <= r * r) mask(x, y) = 1;
          }
      }
      mask = render::close_mask(mask, static_cast<int>(std::ceil(o_.point_silhouette.closing_radius_factor * spacing_ / px)));
    }
    fill_sampling_holes(mask, camera);
    return mask;
  }

  // The holes of every view's silhouette deeper than the hull's tolerance (a shallower hole is
  // covered by the dilated silhouette the hull is carved with, so no hull tunnel passes through
  // it): one point per hole, the pixel farthest from the foreground.
  struct ViewHoles {
    std::vector<const OrthoCamera*> camera;
    std::vector<std::vector<Eigen::Vector2d>> centre;  // per camera
    std::size_t total = 0;
  };

  ViewHoles view_holes(const std::vector<StereoPair>& pairs, const detail::VoxelGrid& g) const {
    ViewHoles out;
    const double tolerance = std::ceil(0.5 * std::sqrt(3.0) * g.h / scales_.pixel_size);
    for (const auto& p : pairs)
      for (int c = 0; c < 2; ++c) out.camera.push_back(&p.camera[c]);
    out.centre.resize(out.camera.size());
    tbb::parallel_for(std::size_t{0}, out.camera.size(), [&](std::size_t k) {
      out.centre[k] = hole_centres(pairs[k / 2].silhouette[k % 2], tolerance);
    });
    for (const auto& c : out.centre) out.total += c.size();
    return out;
  }

  static std::vector<Eigen::Vector2d> hole_centres(const MaskImage& silhouette, double min_depth) {
    std::vector<Eigen::Vector2d> centres;
    const Window w = foreground_window(silhouette);
    if (w.width == 0) return centres;
    MaskImage background = crop(silhouette, w);
    for (auto& v : background.pixels) v = v ? 0 : 1;
    const DistanceField field = distance_transform(background);  // outside the window: foreground
    std::vector<int> label(background.pixels.size(), -1);
    std::vector<int> stack;
    int next = 0;
    for (int y0 = 0; y0 < background.height; ++y0)
      for (int x0 = 0; x0 < background.width; ++x0) {
        const std::size_t s0 = background.index(x0, y0);
        if (!background.pixels[s0] || label[s0] >= 0) continue;
        bool border = false;
        float depth = 0.0f;
        int best = static_cast<int>(s0);
        label[s0] = next;
        stack.assign(1, static_cast<int>(s0));
        while (!stack.empty()) {
          const int i = stack.back();
          stack.pop_back();
          const int x = i % background.width, y = i / background.width;
          if (x == 0 || y == 0 || x == background.width - 1 || y == background.height - 1) border = true;
          if (field.distance.pixels[static_cast<std::size_t>(i)] > depth) {
            depth = field.distance.pixels[static_cast<std::size_t>(i)];
            best = i;
          }
          const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
          for (const auto& [a, b] : nb) {
            if (!background.contains(a, b)) continue;
            const std::size_t j = background.index(a, b);
            if (!background.pixels[j] || label[j] >= 0) continue;
            label[j] = next;
            stack.push_back(static_cast<int>(j));
          }
        }
        ++next;
        if (!border && depth > min_depth)
          centres.emplace_back(best % background.width + w.x + 0.5, best / background.width + w.y + 0.5);
      }
    return centres;
  }

  // One bit per hole of ViewHoles: whether the closed polyline's projection encloses it (even-odd).
  static std::vector<std::uint64_t> holes_enclosed(const ViewHoles& holes, const std::vector<Vec3>& loop) {
    std::vector<std::uint64_t> bits((holes.total + 63) / 64, 0);
    std::size_t bit = 0;
    std::vector<Eigen::Vector2d> polygon(loop.size());
    for (std::size_t k = 0; k < holes.camera.size(); ++k) {
      for (std::size_t i = 0; i < loop.size(); ++i) polygon[i] = holes.camera[k]->project(loop[i]);
      for (const Eigen::Vector2d& c : holes.centre[k]) {
        bool inside = false;
        for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
          const Eigen::Vector2d &a = polygon[i], &b = polygon[j];
          if ((a.y() > c.y()) != (b.y() > c.y()) && c.x() < (b.x() - a.x()) * (c.y() - a.y()) / (b.y() - a.y()) + a.x())
            inside = !inside;
        }
        if (inside) bits[bit / 64] |= std::uint64_t{1} << (bit % 64);
        ++bit;
      }
    }
    return bits;
  }

  // A hole narrower than a voxel cannot be a tunnel of the grid (the hull test tolerates half a
  // voxel diagonal), and gaps between samples are not holes of the shape.
  void fill_sampling_holes(MaskImage& mask, const OrthoCamera& camera) const {
    const double gap_px = points_ ? o_.hole_scale * spacing_ / camera.pixel_size : 0.0;
    const double scale_px = std::max(scales_.voxel_size / camera.pixel_size, gap_px);
    const Window w = foreground_window(mask);
    if (w.width == 0) return;
    MaskImage window = crop(mask, w);
    if (fill_small_holes(window, static_cast<std::int64_t>(std::floor(M_PI * scale_px * scale_px))) > 0)
      paste(window, w, mask);
  }

  // Median over the silhouettes of their boundary roughness at sigma_px (see the options).
  static double median_roughness(const std::vector<StereoPair>& pairs, double sigma_px) {
    std::vector<double> r(2 * pairs.size(), 0.0);
    tbb::parallel_for(std::size_t{0}, r.size(), [&](std::size_t k) {
      const MaskImage& s = pairs[k / 2].silhouette[k % 2];
      const Window w = foreground_window(s);
      if (w.width > 0) r[k] = boundary_roughness(crop(s, w), sigma_px);
    });
    std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
    return r[r.size() / 2];
  }

  std::vector<StereoPair> stereo_pairs(const std::vector<Vec3>& directions) const {
    std::vector<StereoPair> pairs(directions.size());
    tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) { pairs[k] = stereo_pair(directions[k]); });
    return pairs;
  }

  // The scale of the roughness test (see NaiveSkeletonOptions::noise_ratio), in pixels.
  [[nodiscard]] double roughness_sigma_px() const {
    const double edge_px = geometry::mean_edge_length(local_) / scales_.pixel_size;
    return std::max(1.0, std::min(scales_.voxel_size / scales_.pixel_size, 0.5 * edge_px));
  }

  struct Roughness {
    double fine = 0.0, coarse = 0.0;
    [[nodiscard]] double ratio() const { return coarse > 0.0 ? fine / coarse : 0.0; }
  };

  [[nodiscard]] Roughness roughness(const std::vector<StereoPair>& pairs, double sigma_px) const {
    return {median_roughness(pairs, sigma_px), median_roughness(pairs, 2.0 * sigma_px)};
  }

  [[nodiscard]] bool noisy(const Roughness& r) const {
    return r.ratio() > o_.noise_ratio && r.fine >= o_.noise_min_roughness;
  }

  // Noisy surfaces (see NaiveSkeletonOptions::noise_ratio and noise_residual): first the surface
  // is smoothed until its vertex noise is below noise_residual pixels and the silhouettes are
  // drawn again; then they are smoothed at the scale where their roughness stopped growing.
  // Returns the pruning slack of the perceptual core (the reach of the noise left, in model
  // units), 0 when the part is not noisy.
  double denoise(const std::vector<Vec3>& directions, std::vector<StereoPair>& pairs) {
    if (points_ || !(o_.noise_ratio > 0.0) || pairs.empty()) return 0.0;
    double sigma = roughness_sigma_px();
    Roughness r = roughness(pairs, sigma);
    stats_.roughness_ratio = std::max(stats_.roughness_ratio, r.ratio());
    if (!noisy(r)) return 0.0;
    ++stats_.noisy_parts;
    if (o_.noise_residual > 0.0 && denoise_surface()) {
      // The silhouettes are drawn again; what is left of the noise is measured on them (the
      // smoothing and the pruning slack below shrink with it).
      pairs = stereo_pairs(directions);
      sigma = roughness_sigma_px();
      r = roughness(pairs, sigma);
      stats_.denoised_roughness_ratio = std::max(stats_.denoised_roughness_ratio, r.ratio());
    }
    tbb::parallel_for(std::size_t{0}, 2 * pairs.size(), [&](std::size_t k) {
      StereoPair& p = pairs[k / 2];
      MaskImage& s = p.silhouette[k % 2];
      s = smooth_mask(s, o_.noise_smoothing * sigma);
      fill_sampling_holes(s, p.camera[k % 2]);
    });
    return o_.noise_prune * r.coarse * scales_.pixel_size;
  }

  // Vertex noise (detail::vertex_noise_sigma) smoothed down to noise_residual pixels with
  // uniform Laplacian steps (lambda 1/2: the damped umbrella step, stable on any triangulation).
  // Returns false when the estimate is already below it (nothing done).
  bool denoise_surface() {
    constexpr double kLambda = 0.5;
    const detail::VertexRing ring = detail::vertex_ring(local_);
    const double sigma = detail::vertex_noise_sigma(local_, ring);
    const int steps = detail::denoising_steps(sigma, o_.noise_residual * scales_.pixel_size, kLambda);
    logger().debug("naive skeleton: vertex noise {:.3g} ({:.2f} px), {} smoothing steps", sigma,
                   sigma / scales_.pixel_size, steps);
    if (steps == 0) return false;
    detail::laplacian_smooth_vertices(local_, ring, steps, kLambda);
    stats_.denoising_steps = std::max(stats_.denoising_steps, steps);
    return true;
  }

  // §5.1.1: the second camera looks along the least principal component of the first
  // silhouette; the pair shares the major component as image y (the scanline direction).
  StereoPair stereo_pair(const Vec3& d) const {
    const Vec3 hint = std::abs(d.y()) < 0.999 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    const double coarse = scales_.pixel_size * image_size_ / std::min(o_.pca_resolution, image_size_);
    const int n_coarse = std::min(o_.pca_resolution, image_size_);
    const OrthoCamera probe = render::look_along(-d, hint, Vec3::Zero(), coarse, n_coarse, n_coarse);
    Vec3 up = probe.up();
    const MaskImage s = silhouette(probe);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    double n = 0.0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x)
        if (s(x, y)) {
          const Eigen::Vector2d q(x + 0.5, y + 0.5);
          mean += q;
          second += q * q.transpose();
          n += 1.0;
        }
    if (n >= 3.0) {
      mean /= n;
      const Eigen::Matrix2d cov = second / n - mean * mean.transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
      if (eig.eigenvalues()(1) > (1.0 + 1e-6) * eig.eigenvalues()(0)) {
        const Eigen::Vector2d major = eig.eigenvectors().col(1);
        up = (major.x() * probe.right() - major.y() * probe.up()).normalized();  // rows grow downwards
        if (up.dot(probe.up()) < 0) up = -up;
      }
    }
    const Vec3 back = d.normalized();
    const Vec3 right = up.cross(back).normalized();
    up = back.cross(right).normalized();
    StereoPair pair;
    pair.camera[0] = render::from_frame(right, up, Vec3::Zero(), scales_.pixel_size, image_size_, image_size_);
    pair.camera[1] = render::from_frame(-back, up, Vec3::Zero(), scales_.pixel_size, image_size_, image_size_);
    for (int c = 0; c < 2; ++c) pair.silhouette[c] = silhouette(pair.camera[c]);
    return pair;
  }

  MedialPixels medial_pixels(const MaskImage& silhouette) const {
    MedialPixels m;
    m.row_start.assign(static_cast<std::size_t>(silhouette.height) + 1, 0);
    const Window w = foreground_window(silhouette);
    if (w.width == 0) return m;
    const MaskImage sil = crop(silhouette, w);
    const DistanceField field = distance_transform(sil);
    const MaskImage axis = medial_axis(sil, field, o_.medial_axis);
    for (int y = 0; y < silhouette.height; ++y) {
      if (y >= w.y && y < w.y + w.height)
        for (int x = 0; x < sil.width; ++x)
          if (axis(x, y - w.y)) {
            m.column.push_back(x + w.x);
            // Distances are to background pixel centres: the boundary is half a pixel nearer.
            m.thickness.push_back(std::max(0.5f, field.distance(x, y - w.y) - 0.5f));
          }
      m.row_start[static_cast<std::size_t>(y) + 1] = static_cast<int>(m.column.size());
    }
    return m;
  }

  // Eq. 5.2-5.3: rays x = p, y = q (camera 1) and z = k, y = q (camera 2) meet at (p, q, k).
  std::vector<Vote> match_scanlines(const StereoPair& pair) const {
    std::vector<Vote> out;
    const OrthoCamera& c1 = pair.camera[0];
    const Vec3 X = c1.right(), Y = c1.up(), Z = c1.back();
    const double ps = scales_.pixel_size, half = 0.5 * image_size_;
    for (int row = 0; row < image_size_; ++row) {
      const MedialPixels &a = pair.medial[0], &b = pair.medial[1];
      const int a0 = a.row_start[static_cast<std::size_t>(row)], a1 = a.row_start[static_cast<std::size_t>(row) + 1];
      const int b0 = b.row_start[static_cast<std::size_t>(row)], b1 = b.row_start[static_cast<std::size_t>(row) + 1];
      const double y = (half - row - 0.5) * ps;
      for (int i = a0; i < a1; ++i) {
        const double x = (a.column[static_cast<std::size_t>(i)] + 0.5 - half) * ps;
        for (int j = b0; j < b1; ++j) {
          const double z = -(b.column[static_cast<std::size_t>(j)] + 0.5 - half) * ps;  // camera 2 sees -z'
          const double r = std::min(a.thickness[static_cast<std::size_t>(i)], b.thickness[static_cast<std::size_t>(j)]) * ps;
          out.push_back({x * X + y * Y + z * Z, r});
        }
      }
    }
    return out;
  }

  detail::VoxelGrid make_grid() const {
    detail::VoxelGrid g;
    const Vec3 lo = local_.V.colwise().minCoeff().transpose(), hi = local_.V.colwise().maxCoeff().transpose();
    g.h = scales_.voxel_size;
    g.origin = lo - Vec3::Constant(g.h);
    const Eigen::Vector3i n = (((hi - lo) / g.h).array().ceil().cast<int>() + 2).max(3).matrix();
    g.allocate(n.x(), n.y(), n.z());
    return g;
  }

  // Eq. 5.4 (one vote per point) and Eq. 5.5 (radius = minimum thickness of the votes).
  void accumulate(const std::vector<std::vector<Vote>>& votes, detail::VoxelGrid& g) const {
    for (std::size_t k = 0; k < votes.size(); ++k)
      for (const Vote& v : votes[k]) {
        const std::int64_t i = g.locate(v.p);
        if (i < 0) continue;
        const auto u = static_cast<std::size_t>(i);
        ++g.votes[u];
        if (g.last_view[u] != static_cast<std::int32_t>(k)) {
          g.last_view[u] = static_cast<std::int32_t>(k);
          ++g.views[u];
        }
        g.radius[u] = std::min(g.radius[u], static_cast<float>(v.r));
        for (int c = 0; c < 3; ++c) g.sum[3 * u + static_cast<std::size_t>(c)] += v.p(c);
        ++stats_.votes;
      }
  }

  // §5.1.3: a voxel whose centre projects outside a silhouette is outside the visual hull.
  void carve_visual_hull(const std::vector<StereoPair>& pairs, detail::VoxelGrid& g) const {
    const int tolerance = static_cast<int>(std::ceil(0.5 * std::sqrt(3.0) * g.h / scales_.pixel_size));
    std::vector<const OrthoCamera*> cams;
    for (const auto& p : pairs)
      for (int c = 0; c < 2; ++c) cams.push_back(&p.camera[c]);
    std::vector<MaskImage> masks(cams.size());
    tbb::parallel_for(std::size_t{0}, masks.size(), [&](std::size_t k) {
      masks[k] = render::dilate_mask(pairs[k / 2].silhouette[k % 2], tolerance);
    });
    tbb::parallel_for(0, g.nz, [&](int z) {
      for (int y = 0; y < g.ny; ++y)
        for (int x = 0; x < g.nx; ++x) {
          const std::int64_t i = g.index(x, y, z);
          const Vec3 c = g.center(i);
          bool inside = true;
          for (std::size_t k = 0; k < cams.size() && inside; ++k) {
            const Eigen::Vector2d uv = cams[k]->project(c);
            inside = masks[k].at_or(static_cast<int>(std::floor(uv.x())), static_cast<int>(std::floor(uv.y())), 0) != 0;
          }
          g.hull[static_cast<std::size_t>(i)] = inside ? 1 : 0;
          if (!inside) g.votes[static_cast<std::size_t>(i)] = g.views[static_cast<std::size_t>(i)] = 0;
        }
    });
  }

  void count_voxels(const detail::VoxelGrid& g) const {
    for (std::size_t i = 0; i < g.size(); ++i) {
      stats_.hull_voxels += g.hull[i];
      stats_.voted_voxels += g.votes[i] > 0 ? 1 : 0;
    }
  }

  // Where the surface is closed, a voxel centre is inside the solid when an odd number of
  // surface layers lies in front of it along the grid's z columns (parity). Columns with an odd
  // number of layers cross an open surface and are left to the visual hull alone.
  // Parts thinner than a voxel contain no voxel centre: there the voxels the surface passes
  // through stand for them. Of those, only the ones a thin part needs are kept (see
  // keep_connected_surface), so the skeleton stays inside thick parts.
  void carve_outside_solid(detail::VoxelGrid& g) const {
    const Vec3 center = g.origin + 0.5 * g.h * Vec3(g.nx, g.ny, g.nz);
    OrthoCamera cam = render::from_frame(Vec3(1, 0, 0), Vec3(0, 1, 0), center, g.h, g.nx, g.ny);
    const auto layers = render::render_depth_layers(local_, cam);
    std::vector<std::uint8_t> solid(g.size(), 1);
    tbb::parallel_for(0, g.ny, [&](int row) {
      for (int x = 0; x < g.nx; ++x) {
        const auto& depths = layers[static_cast<std::size_t>(row) * g.nx + x];
        if (depths.size() % 2 == 1) continue;
        // Image row 0 is the top (largest y): voxel y index = ny - 1 - row.
        const int y = g.ny - 1 - row;
        for (int z = 0; z < g.nz; ++z) {
          const std::int64_t i = g.index(x, y, z);
          const double depth = cam.depth(g.center(i));
          const auto in_front = std::lower_bound(depths.begin(), depths.end(), static_cast<float>(depth)) - depths.begin();
          if (in_front % 2 == 0) solid[static_cast<std::size_t>(i)] = 0;
        }
      }
    });
    for (std::size_t i = 0; i < g.size(); ++i) solid[i] = solid[i] && g.hull[i];
    const std::vector<std::uint8_t> keep = detail::keep_connected_surface(g, solid, surface_voxels(g));
    std::size_t kept = 0;
    for (std::size_t i = 0; i < g.size(); ++i) kept += keep[i];
    if (kept == 0) return;  // nothing of the solid at this resolution: the visual hull alone
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (keep[i] && !g.hull[i]) {  // a surface connector outside the dilated hull: no votes
        g.hull[i] = 1;
        g.votes[i] = g.views[i] = 0;
      } else if (!keep[i]) {
        g.hull[i] = 0;
        g.votes[i] = g.views[i] = 0;
      }
    }
  }

  // A cloud's samples are opaque points of a closed surface (§5.1.5 renders them as such): the
  // solid they bound is the closing of their voxels by the reach of a sampling gap, with the
  // cavity it encloses (detail::sampled_solid). Hull voxels outside it are dropped, as the
  // mesh's parity test drops them, so the hull's extra volume in concavities (§5.1.7) carries no
  // branch. The reach is hole_scale / 2 spacings (the gaps the silhouettes' hole filling treats
  // as sampling gaps) plus half a voxel diagonal (a sample lies anywhere in its voxel). When the
  // exterior got in (a scan hole wider than the reach: nothing is enclosed but the shell), the
  // visual hull alone is kept (a leak leaves a hollow shell: under 1/20 of the kept voxels lie
  // in a cavity; 0.2-0.6 on closed sampled shapes, < 0.001 on the leaking shared scans).
  // Off by default (cloud_solid): measured mixed, docs/skeleton.md session 8.
  void carve_outside_samples(detail::VoxelGrid& g) const {
    std::vector<std::uint8_t> samples(g.size(), 0);
    for (Eigen::Index i = 0; i < local_.V.rows(); ++i) {
      const std::int64_t v = g.locate(local_.V.row(i).transpose());
      if (v >= 0) samples[static_cast<std::size_t>(v)] = 1;
    }
    const double reach = 0.5 * o_.hole_scale * spacing_ / g.h + 0.5 * std::sqrt(3.0);
    const detail::SampledSolid sampled = detail::sampled_solid(g, samples, reach);
    const std::vector<std::uint8_t>& solid = sampled.solid;
    std::size_t hull = 0, kept = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      hull += g.hull[i];
      kept += g.hull[i] && solid[i];
    }
    logger().debug("naive skeleton: cloud solid reach {:.2f} voxels, {} of {} hull voxels kept, cavity {} voxels",
                   reach, kept, hull, sampled.cavity);
    if (kept == 0 || 20 * sampled.cavity < kept) return;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (!solid[i]) {
        g.hull[i] = 0;
        g.votes[i] = g.views[i] = 0;
      }
  }

  // Voxels the surface passes through: every triangle sampled at most half a voxel apart, so a
  // connected surface gives a 26-connected set of voxels.
  std::vector<std::uint8_t> surface_voxels(const detail::VoxelGrid& g) const {
    std::vector<std::uint8_t> surface(g.size(), 0);
    // Every write sets a 1: the faces can be sampled in any order, in parallel.
    tbb::parallel_for(tbb::blocked_range<int>(0, local_.n_faces(), 4096), [&](const auto& range) {
      for (int f = range.begin(); f < range.end(); ++f) {
        const Vec3 a = local_.vertex(local_.F(f, 0)), b = local_.vertex(local_.F(f, 1)), c = local_.vertex(local_.F(f, 2));
        const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const int n = std::max(1, static_cast<int>(std::ceil(2.0 * longest / g.h)));
        for (int i = 0; i <= n; ++i)
          for (int j = 0; i + j <= n; ++j) {
            const Vec3 p = a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n);
            const std::int64_t v = g.locate(p);
            if (v >= 0) std::atomic_ref<std::uint8_t>(surface[static_cast<std::size_t>(v)]).store(1, std::memory_order_relaxed);
          }
      }
    });
    return surface;
  }

  const NaiveSkeletonOptions& o_;
  Scales scales_;
  NaiveSkeletonStats& stats_;
  StageTimes& times_;
  detail::Frame frame_;
  TriMesh local_;
  bool points_ = false;
  double spacing_ = 0.0;
  std::vector<double> local_spacing_;
  int image_size_ = 0;
  int genus_ = -1;
  bool closed_oriented_ = false;  // silhouettes from the triangles of one orientation suffice
};

void check_shape(const TriMesh& shape) {
  if (!shape.V.allFinite()) throw InvalidInputError("naive skeleton: non-finite vertex coordinates");
  if (shape.n_faces() > 0) {
    if (shape.F.minCoeff() < 0 || shape.F.maxCoeff() >= shape.n_vertices())
      throw InvalidInputError("naive skeleton: face index out of range");
  } else if (shape.n_vertices() < 4) {
    throw InvalidInputError(fmt::format("naive skeleton: a point cloud needs at least 4 points (got {})",
                                        shape.n_vertices()));
  }
  if (shape.n_vertices() == 0) throw InvalidInputError("naive skeleton: empty shape");
}

}  // namespace

NaiveSkeletonResult compute_naive_skeleton(const TriMesh& shape, const NaiveSkeletonOptions& options,
                                           const ProgressCallback& progress) {
  options.validate();
  check_shape(shape);
  NaiveSkeletonResult result;
  Timer t;
  const Scales scales = model_scales(shape, options);
  const std::vector<TriMesh> parts = options.split_parts ? detail::split_parts(shape) : std::vector<TriMesh>{shape};
  result.times.emplace_back("parts", t.seconds());
  std::vector<SkeletonGraph> graphs;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    PartSkeletonizer part(parts[i], scales, options, result.stats, result.times);
    graphs.push_back(part.run(progress));
    report_progress(progress, "skeleton", static_cast<double>(i + 1) / static_cast<double>(parts.size()));
  }
  result.stats.parts = static_cast<int>(parts.size());
  result.graph = merged(graphs);
  if (result.graph.n_nodes() == 0)
    throw InvalidInputError("naive skeleton: the visual hull is empty (a flat or degenerate shape?)");
  logger().debug("naive skeleton: {} parts, {} votes, {} voted voxels, {} hull voxels, {} tree nodes",
                 result.stats.parts, result.stats.votes, result.stats.voted_voxels, result.stats.hull_voxels,
                 result.stats.tree_nodes);
  return result;
}

}  // namespace polyskel::skeleton
