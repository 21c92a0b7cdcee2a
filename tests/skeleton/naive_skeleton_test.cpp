// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/naive_skeleton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "polyskel/core/error.h"
#include "polyskel/core/parallel.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/geometry/topology_report.h"
#include "polyskel/skeleton/perceptual_skeleton.h"
#include "skeleton/detail/shape_parts.h"
#include "skeleton/detail/surface_noise.h"
#include "skeleton/detail/voxel_topology.h"
#include "support/shapes.h"

namespace polyskel::skeleton {
namespace {

// Smaller than the thesis defaults so the suite stays fast; the shapes are simple.
NaiveSkeletonOptions test_options() {
  NaiveSkeletonOptions o;
  o.resolution = 256;
  o.grid = 64;
  return o;
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

TEST(HemisphereDirections, twenty_one_distinct_unit_directions) {
  const auto dirs = hemisphere_directions(1);
  ASSERT_EQ(dirs.size(), 21u);
  EXPECT_LT((dirs[0] - Vec3(0, 0, 1)).norm(), 1e-12);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_NEAR(dirs[i].norm(), 1.0, 1e-12);
    for (std::size_t j = i + 1; j < dirs.size(); ++j) EXPECT_LT(std::abs(dirs[i].dot(dirs[j])), 0.99);
  }
  EXPECT_EQ(hemisphere_directions(0).size(), 6u);
  EXPECT_EQ(hemisphere_directions(2).size(), 81u);
}

TEST(PartTopology, agrees_with_the_full_topology_report) {
  const TriMesh torus = test::torus(1.0, 0.3, 24, 12);
  TriMesh flipped = torus;  // one face turned: closed and manifold, not oriented
  std::swap(flipped.F(0, 1), flipped.F(0, 2));
  TriMesh open = test::capsule(0.3, 1.0, 16);  // one face removed: a border
  open.F = open.F.topRows(open.n_faces() - 1).eval();
  TriMesh pinched = test::merged({test::icosphere(1), test::transformed(test::icosphere(1), Eigen::Matrix3d::Identity(), Vec3(2, 0, 0))});
  const int second = test::icosphere(1).n_vertices();  // weld a vertex of the second sphere to one of the first
  for (Eigen::Index f = 0; f < pinched.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (pinched.F(f, k) == second) pinched.F(f, k) = 0;
  const std::vector<TriMesh> meshes{torus, test::merged({torus, test::transformed(torus, Eigen::Matrix3d::Identity(), Vec3(5, 0, 0))}),
                                    test::capsule(0.3, 1.0, 16), flipped, open, pinched};
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const geometry::TopologyReport full = geometry::compute_topology_report(meshes[i]);
    const detail::PartTopology fast = detail::part_topology(meshes[i]);
    EXPECT_EQ(fast.closed_oriented, full.closed && full.edge_manifold && full.oriented) << "mesh " << i;
    EXPECT_EQ(fast.genus, full.closed && full.edge_manifold && full.vertex_manifold ? full.genus : -1) << "mesh " << i;
  }
  EXPECT_EQ(detail::part_topology(meshes[1]).genus, 2);
  EXPECT_FALSE(detail::part_topology(flipped).closed_oriented);
  EXPECT_TRUE(detail::part_topology(pinched).closed_oriented);
  EXPECT_EQ(detail::part_topology(pinched).genus, -1);
}

TEST(NaiveSkeleton, parts_are_split_by_connectivity_after_welding_coincident_vertices) {
  const TriMesh sphere = test::icosphere(2);
  // Two separate spheres: two parts of equal size.
  const TriMesh two = test::merged({sphere, test::transformed(sphere, Eigen::Matrix3d::Identity(), Vec3(3, 0, 0))});
  const std::vector<TriMesh> parts = detail::split_parts(two);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].n_faces(), sphere.n_faces());
  EXPECT_EQ(parts[1].n_faces(), sphere.n_faces());
  // The same two spheres as a soup (every triangle with its own three vertices): welded back
  // into the same two parts (unwelded they would be hundreds of tiny parts, kept whole).
  TriMesh soup;
  soup.V.resize(3 * two.n_faces(), 3);
  soup.F.resize(two.n_faces(), 3);
  for (int f = 0; f < two.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) = two.V.row(two.F(f, k));
      soup.F(f, k) = 3 * f + k;
    }
  const std::vector<TriMesh> welded = detail::split_parts(soup);
  ASSERT_EQ(welded.size(), 2u);
  EXPECT_EQ(welded[0].n_faces(), sphere.n_faces());
}

TEST(NaiveSkeleton, capsule_is_one_branch_on_the_axis) {
  constexpr double kRadius = 0.3, kHalf = 1.2;
  const TriMesh capsule = test::capsule(kRadius, kHalf, 48);
  const auto r = compute_naive_skeleton(capsule, test_options());
  const auto s = compute_stats(r.graph);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.loops, 0);
  EXPECT_EQ(s.leaves, 2);
  EXPECT_EQ(s.joints, 0);
  double max_off = 0.0, lo = 1e9, hi = -1e9;
  for (int i = 0; i < r.graph.n_nodes(); ++i) {
    const Vec3 p = r.graph.node(i);
    max_off = std::max(max_off, distance_to_segment(p, Vec3(-kHalf, 0, 0), Vec3(kHalf, 0, 0)));
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
    EXPECT_GT(r.graph.radius(i), 0.0);
  }
  EXPECT_LT(max_off, 0.25 * kRadius);    // centred
  EXPECT_GT(hi - lo, 1.5 * kHalf);       // spans most of the axis
}

TEST(NaiveSkeleton, torus_has_one_loop_around_the_core_circle) {
  constexpr double R = 1.0, r = 0.3;
  const TriMesh torus = test::transformed(test::torus(R, r, 96, 32),
                                          Eigen::AngleAxisd(0.4, Vec3(1, 0, 0)).toRotationMatrix(), Vec3(0.2, -0.1, 0.3));
  const auto result = compute_naive_skeleton(torus, test_options());
  const auto s = compute_stats(result.graph);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.loops, 1);
  const Eigen::Matrix3d inv = Eigen::AngleAxisd(-0.4, Vec3(1, 0, 0)).toRotationMatrix();
  double sum = 0.0;
  for (int i = 0; i < result.graph.n_nodes(); ++i) {
    const Vec3 p = inv * (result.graph.node(i) - Vec3(0.2, -0.1, 0.3));
    const double off = std::hypot(std::hypot(p.x(), p.y()) - R, p.z());
    sum += off;
    EXPECT_LT(off, r);  // inside the tube
  }
  // Known limitation (issue 4 report): a few nodes near where the loop is closed sit up to
  // ~0.9 r off the core circle; the mean stays small.
  EXPECT_LT(sum / result.graph.n_nodes(), 0.2 * r);
}

TEST(NaiveSkeleton, three_armed_star_has_three_leaves_one_joint) {
  // A T of 2x2-voxel arms: along +x, -x and +y from a central block.
  std::vector<std::array<int, 3>> voxels;
  for (int x = -8; x < 10; ++x)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) voxels.push_back({x, a, b});
  for (int y = 2; y < 10; ++y)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) voxels.push_back({a, y, b});
  const TriMesh star = test::voxel_surface(voxels, 2);
  const auto result = compute_naive_skeleton(star, test_options());
  const auto s = compute_stats(result.graph);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.loops, 0);
  // Known limitation (docs/skeleton.md): the square end of the stem forks into two short
  // branches to its corners (leaf radii ~0 there, so the zones of §5.1.4 do not meet); the
  // three arms are always there.
  EXPECT_GE(s.leaves, 3);
  EXPECT_LE(s.leaves, 4);
  EXPECT_GE(s.joints, 1);
  // Arm centre lines: y = z = 1 for the bar, x = z = 1 for the stem; every node inside an arm
  // (half-diagonal of the 2 x 2 section: sqrt(2)), most within half a unit.
  int near_axis = 0;
  for (int i = 0; i < result.graph.n_nodes(); ++i) {
    const Vec3 p = result.graph.node(i);
    const double bar = distance_to_segment(p, Vec3(-8, 1, 1), Vec3(10, 1, 1));
    const double stem = distance_to_segment(p, Vec3(1, 1, 1), Vec3(1, 10, 1));
    EXPECT_LT(std::min(bar, stem), std::sqrt(2.0));
    near_axis += std::min(bar, stem) < 0.5 ? 1 : 0;
  }
  EXPECT_GT(near_axis, 0.8 * result.graph.n_nodes());
}

TEST(NaiveSkeleton, square_bar_ends_on_its_axis_not_in_a_corner) {
  // A 16 x 2 x 2 bar: the medial axes of its blunt ends run into the corners (a hoof, a box).
  // The tips inside the zone of a node farther in are cut (trim_tips), so the skeleton ends
  // nearer the axis y = z = 1.
  std::vector<std::array<int, 3>> voxels;
  for (int x = 0; x < 16; ++x)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) voxels.push_back({x, a, b});
  const TriMesh bar = test::voxel_surface(voxels, 2);
  const auto max_leaf_offset = [&](bool trim) {
    NaiveSkeletonOptions o = test_options();
    o.trim_tips = trim;
    const auto r = compute_naive_skeleton(bar, o);
    EXPECT_EQ(compute_stats(r.graph).components, 1);
    const std::vector<int> degree = degrees(r.graph);
    double worst = 0.0;
    for (int i = 0; i < r.graph.n_nodes(); ++i)
      if (degree[static_cast<std::size_t>(i)] == 1)
        worst = std::max(worst, distance_to_segment(r.graph.node(i), Vec3(-10, 1, 1), Vec3(30, 1, 1)));
    return worst;
  };
  // The corners are sqrt(2) off the axis; measured 0.65 trimmed, 1.22 untrimmed.
  EXPECT_LT(max_leaf_offset(true), 0.75);
  EXPECT_GT(max_leaf_offset(false), 1.0);
}

// Gaussian vertex noise of sigma_rel times the bounding-box diagonal (Table 5.1's experiment).
// Box-Muller on the raw generator, so the shape is the same with every standard library.
TriMesh with_vertex_noise(TriMesh mesh, double sigma_rel, std::uint64_t seed) {
  const double diagonal = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  std::mt19937_64 rng(seed);
  const auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) / 9007199254740992.0; };
  for (Eigen::Index i = 0; i < mesh.V.size(); ++i)
    mesh.V.data()[i] += sigma_rel * diagonal * std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform());
  return mesh;
}

// RMS distance of the vertices from the capsule's surface (radius r around the segment).
double rms_off_capsule(const TriMesh& mesh, double r, double half_length) {
  double sum = 0.0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const double d = distance_to_segment(mesh.vertex(v), Vec3(-half_length, 0, 0), Vec3(half_length, 0, 0)) - r;
    sum += d * d;
  }
  return std::sqrt(sum / mesh.n_vertices());
}

TEST(SurfaceNoise, vertex_noise_is_estimated_and_smoothed_down_to_the_residual) {
  const TriMesh clean = test::capsule(0.3, 1.2, 96);
  const detail::VertexRing ring = detail::vertex_ring(clean);
  const double diagonal = geometry::bounding_box(clean.V).diagonal();
  const double sigma = 0.005 * diagonal;
  TriMesh noisy = with_vertex_noise(clean, 0.005, 3);
  const double estimate = detail::vertex_noise_sigma(noisy, ring);
  EXPECT_GT(estimate, 0.85 * sigma);
  EXPECT_LT(estimate, 1.15 * sigma);
  EXPECT_LT(detail::vertex_noise_sigma(clean, ring), 0.25 * sigma);  // curvature only
  // Noise off the surface before: sigma (its normal component); after smoothing to sigma / 4:
  // about that, plus the shrinkage of the round surface.
  EXPECT_GT(rms_off_capsule(noisy, 0.3, 1.2), 0.8 * sigma);
  const int steps = detail::denoising_steps(estimate, 0.25 * estimate, 0.5);
  EXPECT_EQ(steps, static_cast<int>(std::ceil(15.0 / (4.0 * M_PI / std::sqrt(3.0) * 0.5))));
  detail::laplacian_smooth_vertices(noisy, ring, steps, 0.5);
  EXPECT_LT(rms_off_capsule(noisy, 0.3, 1.2), 0.4 * sigma);
  EXPECT_EQ(detail::denoising_steps(sigma, 2.0 * sigma, 0.5), 0);
}

TEST(NaiveSkeleton, noisy_capsule_is_detected_and_stays_one_branch) {
  const TriMesh clean = test::capsule(0.3, 1.2, 96);
  const auto c = compute_naive_skeleton(clean, test_options());
  EXPECT_EQ(c.stats.noisy_parts, 0);
  EXPECT_LT(c.stats.roughness_ratio, test_options().noise_ratio);
  const TriMesh noisy = with_vertex_noise(clean, 0.005, 7);
  const auto n = compute_naive_skeleton(noisy, test_options());
  EXPECT_EQ(n.stats.noisy_parts, 1);
  EXPECT_EQ(n.stats.denoising_steps, 0);  // the surface smoothing is opt-in (noise_residual)
  const auto s = compute_stats(n.graph);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.loops, 0);
  EXPECT_EQ(s.leaves, 2);  // without the noise handling: spurs to the surface
  // Inside the noisy surface: radius 0.3 plus three noise deviations (diagonal about 3.1).
  for (int i = 0; i < n.graph.n_nodes(); ++i)
    EXPECT_LT(distance_to_segment(n.graph.node(i), Vec3(-1.2, 0, 0), Vec3(1.2, 0, 0)), 0.3 + 3 * 0.005 * 3.12);
  NaiveSkeletonOptions off = test_options();
  off.noise_ratio = 0.0;
  EXPECT_GT(compute_stats(compute_naive_skeleton(noisy, off).graph).leaves, 2);
}

TEST(NaiveSkeleton, interlocked_rings_give_two_loops_in_two_components) {
  const TriMesh a = test::torus(1.0, 0.25, 96, 24);
  const TriMesh b = test::transformed(test::torus(1.0, 0.25, 96, 24),
                                      Eigen::AngleAxisd(M_PI / 2, Vec3(1, 0, 0)).toRotationMatrix(), Vec3(1.0, 0, 0));
  const auto result = compute_naive_skeleton(test::merged({a, b}), test_options());
  const auto s = compute_stats(result.graph);
  EXPECT_EQ(s.components, 2);
  EXPECT_EQ(s.loops, 2);
}

TEST(NaiveSkeleton, point_cloud_of_a_torus_has_one_loop) {
  const TriMesh torus = test::torus(1.0, 0.35, 120, 40);
  TriMesh cloud;
  cloud.V = torus.V;  // vertices only: a point cloud
  const auto result = compute_naive_skeleton(cloud, test_options());
  const auto s = compute_stats(result.graph);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.loops, 1);
}

// Area-uniform random samples of a torus around the z axis (rejection on the area element).
Eigen::MatrixX3d torus_samples(double R, double r, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), unit(0.0, 1.0);
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n;) {
    const double u = angle(rng), v = angle(rng);
    if (unit(rng) * (R + r) > R + r * std::cos(v)) continue;
    P.row(i++) = Eigen::RowVector3d((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
  }
  return P;
}

TEST(SampledSolid, a_sampled_sphere_encloses_its_ball_unless_a_hole_lets_the_outside_in) {
  detail::VoxelGrid g;
  g.allocate(40, 40, 40);
  const Vec3 centre(20, 20, 20);
  constexpr double radius = 12.0;
  const auto sample = [&](bool with_hole) {
    std::vector<std::uint8_t> samples(g.size(), 0);
    constexpr int n = 2500;  // about one sample per 0.8 voxel^2
    for (int k = 0; k < n; ++k) {  // Fibonacci sphere
      const double z = 1.0 - 2.0 * (k + 0.5) / n, phi = k * M_PI * (3.0 - std::sqrt(5.0));
      const Vec3 d(std::sqrt(1.0 - z * z) * std::cos(phi), std::sqrt(1.0 - z * z) * std::sin(phi), z);
      if (with_hole && d.z() > 0.8) continue;  // a cap of radius 7 voxels removed
      samples[static_cast<std::size_t>(g.locate(centre + radius * d))] = 1;
    }
    return samples;
  };
  const auto closed = detail::sampled_solid(g, sample(false), 2.0);
  EXPECT_GT(closed.cavity, 0u);
  const auto solid_at = [&](const detail::SampledSolid& s, const Vec3& p) { return s.solid[static_cast<std::size_t>(g.locate(p))] != 0; };
  EXPECT_TRUE(solid_at(closed, centre));
  EXPECT_TRUE(solid_at(closed, centre + Vec3(0, 10.5, 0)));
  EXPECT_FALSE(solid_at(closed, centre + Vec3(0, 0, 15.5)));
  EXPECT_FALSE(solid_at(closed, Vec3(0.5, 0.5, 0.5)));
  const auto open = detail::sampled_solid(g, sample(true), 2.0);
  EXPECT_EQ(open.cavity, 0u);
  EXPECT_FALSE(solid_at(open, centre));
}

TEST(NaiveSkeleton, sparse_point_cloud_of_a_torus_keeps_its_loop_inside_the_tube) {
  constexpr double R = 1.0, r = 0.35;
  TriMesh cloud;
  cloud.V = torus_samples(R, r, 1500, 7);
  NaiveSkeletonOptions o = test_options();
  o.cloud_solid = true;
  const auto result = compute_naive_skeleton(cloud, o);
  const auto s = compute_stats(result.graph);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.loops, 1);
  for (int i = 0; i < result.graph.n_nodes(); ++i) {
    const Vec3 p = result.graph.node(i);
    EXPECT_LT(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()), r);  // inside the tube
  }
}

// The fundamental cycles of a graph (BFS tree, one cycle per non-tree edge), as node lists.
std::vector<std::vector<int>> fundamental_cycles(const SkeletonGraph& g) {
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(g.n_nodes()));
  for (const auto& [a, b] : g.edges) {
    adj[static_cast<std::size_t>(a)].push_back(b);
    adj[static_cast<std::size_t>(b)].push_back(a);
  }
  std::vector<int> parent(adj.size(), -1), depth(adj.size(), -1);
  for (std::size_t s = 0; s < adj.size(); ++s) {
    if (depth[s] >= 0) continue;
    depth[s] = 0;
    std::vector<int> queue{static_cast<int>(s)};
    for (std::size_t k = 0; k < queue.size(); ++k)
      for (const int n : adj[static_cast<std::size_t>(queue[k])])
        if (depth[static_cast<std::size_t>(n)] < 0) {
          depth[static_cast<std::size_t>(n)] = depth[static_cast<std::size_t>(queue[k])] + 1;
          parent[static_cast<std::size_t>(n)] = queue[k];
          queue.push_back(n);
        }
  }
  std::vector<std::vector<int>> cycles;
  for (const auto& [a, b] : g.edges) {
    if (parent[static_cast<std::size_t>(a)] == b || parent[static_cast<std::size_t>(b)] == a) continue;
    std::vector<int> up{a}, down{b};
    while (up.back() != down.back()) {
      auto& deeper = depth[static_cast<std::size_t>(up.back())] >= depth[static_cast<std::size_t>(down.back())] ? up : down;
      deeper.push_back(parent[static_cast<std::size_t>(deeper.back())]);
    }
    up.insert(up.end(), down.rbegin() + 1, down.rend());
    cycles.push_back(up);
  }
  return cycles;
}

// Whether the xy-projection of the closed polyline through `cycle` encloses c (even-odd rule).
bool encloses(const SkeletonGraph& g, const std::vector<int>& cycle, const Eigen::Vector2d& c) {
  bool inside = false;
  for (std::size_t i = 0, j = cycle.size() - 1; i < cycle.size(); j = i++) {
    const Vec3 a = g.node(cycle[i]), b = g.node(cycle[j]);
    if ((a.y() > c.y()) != (b.y() > c.y()) && c.x() < (b.x() - a.x()) * (c.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

TEST(NaiveSkeleton, loops_of_a_genus_two_cloud_go_around_its_two_holes) {
  // Two tori fused side by side (the samples of each inside the other removed): genus 2, the
  // holes at x = -+1.1. Random samples leave the visual hull small tunnels no view sees through
  // and several cuts around one hole; every loop must go around a hole and the two loops
  // around different ones.
  constexpr double R = 1.0, r = 0.35, shift = 1.1;
  const Eigen::MatrixX3d a = torus_samples(R, r, 4000, 3), b = torus_samples(R, r, 4000, 5);
  const auto inside_torus = [&](const Eigen::RowVector3d& p, double cx) {
    return std::hypot(std::hypot(p.x() - cx, p.y()) - R, p.z()) < r;
  };
  std::vector<Eigen::RowVector3d> kept;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const Eigen::RowVector3d p = a.row(i) - Eigen::RowVector3d(shift, 0, 0);
    if (!inside_torus(p, shift)) kept.push_back(p);
  }
  for (Eigen::Index i = 0; i < b.rows(); ++i) {
    const Eigen::RowVector3d p = b.row(i) + Eigen::RowVector3d(shift, 0, 0);
    if (!inside_torus(p, -shift)) kept.push_back(p);
  }
  TriMesh cloud;
  cloud.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) cloud.V.row(static_cast<Eigen::Index>(i)) = kept[i];
  const auto result = compute_naive_skeleton(cloud, test_options());
  const auto s = compute_stats(result.graph);
  EXPECT_EQ(s.components, 1);
  ASSERT_EQ(s.loops, 2);
  const auto cycles = fundamental_cycles(result.graph);
  ASSERT_EQ(cycles.size(), 2u);
  int mask[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    mask[k] = (encloses(result.graph, cycles[static_cast<std::size_t>(k)], Eigen::Vector2d(-shift, 0)) ? 1 : 0) |
              (encloses(result.graph, cycles[static_cast<std::size_t>(k)], Eigen::Vector2d(shift, 0)) ? 2 : 0);
    EXPECT_NE(mask[k], 0) << "loop " << k << " goes around no hole";
  }
  EXPECT_NE(mask[0], mask[1]) << "both loops go around the same holes";
}

TEST(NaiveSkeleton, loop_of_a_cloud_goes_around_a_thin_handle) {
  // A unit ball with a ring handle (core radius 0.6 around (1.2, 0, 0) in the xy plane, tube
  // 0.25): the perceptual core prunes the handle as a terminal branch once the tree has cut it;
  // the loop must come back around the handle's hole, not as a sliver beside the ball.
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  constexpr double R = 0.6, r = 0.25, cx = 1.2;
  const auto in_handle = [&](const Eigen::RowVector3d& p) { return std::hypot(std::hypot(p.x() - cx, p.y()) - R, p.z()) < r; };
  std::vector<Eigen::RowVector3d> kept;
  for (int k = 0; k < 6000; ++k) {
    const Eigen::RowVector3d p = Eigen::RowVector3d(normal(rng), normal(rng), normal(rng)).normalized();
    if (!in_handle(p)) kept.push_back(p);
  }
  const Eigen::MatrixX3d ring = torus_samples(R, r, 3600, 13);
  for (Eigen::Index i = 0; i < ring.rows(); ++i) {
    const Eigen::RowVector3d p = ring.row(i) + Eigen::RowVector3d(cx, 0, 0);
    if (p.norm() > 1.0) kept.push_back(p);
  }
  TriMesh cloud;
  cloud.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) cloud.V.row(static_cast<Eigen::Index>(i)) = kept[i];
  const auto result = compute_naive_skeleton(cloud, test_options());
  const auto s = compute_stats(result.graph);
  EXPECT_EQ(s.components, 1);
  ASSERT_EQ(s.loops, 1);
  const auto cycles = fundamental_cycles(result.graph);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_TRUE(encloses(result.graph, cycles[0], Eigen::Vector2d(cx + 0.15, 0.0)));
}

TEST(NaiveSkeleton, same_result_with_one_and_two_threads) {
  const TriMesh torus = test::torus(1.0, 0.3, 64, 24);
  NaiveSkeletonOptions o = test_options();
  o.resolution = 128;
  NaiveSkeletonResult one, two;
  {
    ThreadLimit limit(1);
    one = compute_naive_skeleton(torus, o);
  }
  {
    ThreadLimit limit(2);
    two = compute_naive_skeleton(torus, o);
  }
  EXPECT_EQ(one.graph.nodes, two.graph.nodes);
  EXPECT_EQ(one.graph.radius, two.graph.radius);
  EXPECT_EQ(one.graph.edges, two.graph.edges);
}

TEST(NaiveSkeleton, bad_input_throws) {
  TriMesh mesh = test::icosphere(2);
  TriMesh nan = mesh;
  nan.V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(compute_naive_skeleton(nan), InvalidInputError);
  TriMesh bad = mesh;
  bad.F(0, 2) = mesh.n_vertices() + 5;
  EXPECT_THROW(compute_naive_skeleton(bad), InvalidInputError);
  EXPECT_THROW(compute_naive_skeleton(TriMesh{}), InvalidInputError);
  TriMesh few;
  few.V = mesh.V.topRows(3);
  EXPECT_THROW(compute_naive_skeleton(few), InvalidInputError);
  NaiveSkeletonOptions o;
  o.grid = 2;
  EXPECT_THROW(compute_naive_skeleton(mesh, o), InvalidInputError);
  o = {};
  o.resolution = 10;
  EXPECT_THROW(o.validate(), InvalidInputError);
  EXPECT_THROW(parse_skeleton_method("medial"), InvalidInputError);
  EXPECT_EQ(parse_skeleton_method("naive"), SkeletonMethod::Naive);
}

}  // namespace
}  // namespace polyskel::skeleton
