// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The accurate perception-based curve-skeleton (thesis §5.2, [LS13a]): silhouettes from a
/// rotation about a principal axis, Smoothed Local Symmetry filtered by local uniqueness and
/// occlusion (contour_symmetry.h), scanline bundles (symmetry_matching.h), back-projection
/// (Eq. 5.7-5.8), thickness (§5.2.4) and curves by 1D moving least squares plus smoothing
/// (§5.2.5).
///
/// Steps and options (thesis value in brackets):
/// | step | source | option (default) |
/// |---|---|---|
/// | views: rotation about a PCA axis over 180 degrees | §5.2.1 (3 degree steps) | `step_deg` (6), `sweep_deg` (180) |
/// | one sequence per PCA axis, clouds merged | beyond §5.2.1 | `sequences` (3; 1 = thesis) |
/// | silhouettes + Phi | §5.2.1 | `resolution` (256), `margin` (0.05), `phi_merge_px` (12) |
/// | SLS + Eq. 4.3/4.4 | §4.2.1 | `symmetry` |
/// | bundles | §5.2.2, Eq. 5.6 | `rows`, `matching` (delta 2 px, >= 3 observations) |
/// | least-squares ray intersection | §5.2.3, Eq. 5.7-5.8 | `max_residual_px` (1), `min_span_deg` (30) |
/// | bundles of the same 3D point grouped | §5.2.2 second pass | `merge_px` (1.5) |
/// | thickness = min DT over the bundle | §5.2.4 | - |
/// | 1D MLS (PCA line projection) | §5.2.5 | `mls_iterations` (3), `mls_radius_px` (4) |
/// | back-projected points outside the shape dropped | beyond §5.2.3 | - |
/// | graph, loops, pruning, smoothing | §5.2.5 | `node_spacing`, `loop_length`, `prune_length`, `smoothing_iterations` |
/// | curves across the cloud's holes, inside the shape, loops <= genus | beyond §5.2.5 | `gap_length`, `join_length`, `join_inside_fraction` |
/// | stop rule: no new 3D points from new views | §5.2.7 asks for it | `stop_rule` (on), `stop_block` (10 views) |
///
/// Deviations (and why):
/// - 6 degree steps at 256 pixels by default, not 3 degrees: with three sequences, the tube
///   benchmark (bench/skeleton/bench_accurate.cpp) is as centred at 6 degrees / 256 px as at
///   3 degrees / 384 px and 5-10 times cheaper. `step_deg` = 3 gives the thesis sequence.
/// - Three sequences, one about each PCA axis. A row plane of a rotation about axis e holds
///   every 3D point of that row, so axis pieces whose tangent is perpendicular to e project on
///   image rows in every view of the sequence and cannot be located by scanline matching
///   (torus and helix seen about an in-plane axis). No tangent is perpendicular to all three
///   axes.
/// - Eq. 5.7's two planes per ray are replaced by the ray's two image-axis planes
///   (right . x = right . o, up . x = up . o): the same least squares, and no division by
///   d_x (Eq. 5.7 is singular for rays with d_x = 0).
/// - Bundles whose views span less than `min_span_deg` are dropped: with 3 degree steps a
///   3-view bundle fixes depth 20 times worse than columns. Observations whose reprojection is
///   more than `max_residual_px` away are removed (a mismatch), the worst first.
/// - Curves: the cloud after MLS is clustered into nodes `node_spacing` x median thickness
///   apart, nodes whose points touch are linked, a spanning tree is taken and the links that
///   close a cycle longer than `loop_length` x thickness are put back (loops), leaf branches
///   shorter than `prune_length` x thickness are pruned, components closer than
///   `bridge_length` x thickness are joined, two leaves facing each other (branch tangents
///   within 60 degrees of the line joining them) closer than `gap_length` x thickness (the
///   geometric mean of the two leaves': a thin piece facing a thick branch from far, a horse's
///   ear and its neck, is no hidden stretch of one tube) are
///   joined by a cubic fitted to both branch ends (parts of the axis hidden in every view of every
///   sequence, e.g. where helix turns overlap), whose points are then centred in the shape's
///   cross-section when the solid is known (the cubic only extrapolates the branches: on the
///   coarse helix it strayed 1.3% of the diagonal from the axis), and the polylines get Taubin lambda/mu smoothing
///   (a Laplacian smoothing that does not shrink closed loops; plain Laplacian pulls a torus
///   axis inwards by ~0.5% of the diagonal).
/// - The shape's solid is known (a surface is required anyway): an inside test from the
///   surface crossings along the pixel columns of three orthographic images (parity, majority
///   of the three; skeleton/detail/solid_probe.h). Back-projected points outside it are
///   mismatches and are dropped (a bundle that took the left leg in some views and the right
///   leg in others meets between the legs: camel 267 of 945 points). Every curve the graph
///   stage adds where the cloud has holes must be at least `join_inside_fraction` inside:
///   gap curves, joins of a leaf to the branch it points at (within 60 degrees, closer than
///   `join_length` x thickness: the cloud thins out at joints, so branches stop short of them;
///   a longer join ran through the body of the noisy horse, parallel to its back, where the
///   nearest inside bridge joins the same pieces at the rump),
///   bridges between components (nearest inside pair first; the straight fallback within
///   `bridge_length` x thickness only for the components no inside pair joins), and the
///   loops still missing (nearest inside node pairs whose graph path is longer than
///   `loop_length` x thickness).
/// - No step makes more loops than the shape's genus when the mesh is a closed manifold (the
///   naive method caps its loop recovery the same way): loops close only where the cloud
///   itself or an inside curve closes them, and never beyond the genus.
/// - The largest component is never dropped as noise (a fist's skeleton is shorter than its
///   thickness).
/// - Phi counts surface sheets, not triangles: crossings of a pixel's ray closer in depth than
///   `phi_merge_px` pixels are one sheet. The thesis' stencil count (every crossing) sees a
///   noisy surface (0.5% of the diagonal along the normals) fold over itself everywhere and
///   marks almost every chord as occluded; a real occlusion is a second part far behind.
///   With `phi_merge_px` = 0 this is the thesis' count.
/// - Silhouettes and Phi are not rasterized view by view: every camera of a rotation sequence
///   sees image row y in the same plane, so the mesh is cut once per sequence by the row planes
///   and each view is a 1D pass over the cross-section segments (skeleton/detail/
///   accurate_slices.h; the same pixel-centre sampling, no per-view triangle setup and no
///   per-pixel depth lists). The solid probe gets its crossings the same way.
/// - Point clouds are not supported (§5.2.7: Phi needs a surface).

#include <functional>
#include <vector>

#include "polyskel/core/progress.h"
#include "polyskel/core/timer.h"
#include "polyskel/core/types.h"
#include "polyskel/render/camera.h"
#include "polyskel/skeleton/contour_symmetry.h"
#include "polyskel/skeleton/skeleton_graph.h"
#include "polyskel/skeleton/symmetry_matching.h"

namespace polyskel::skeleton {

/// ContourSymmetryOptions with the contour smoothing this pipeline uses (sigma 3 px: noisy
/// surfaces make the occluding contour jagged at the pixel scale).
inline ContourSymmetryOptions accurate_symmetry_defaults() {
  ContourSymmetryOptions o;
  o.smoothing_px = 3.0;
  return o;
}

struct AccurateSkeletonOptions {
  int resolution = 256;     ///< silhouette size in pixels (square)
  double margin = 0.05;     ///< image border, fraction of the image
  double phi_merge_px = 12.0; ///< Eq. 4.3: crossings this close in depth are one sheet
  double step_deg = 6.0;    ///< rotation step (§5.2.1: 3 degrees; see the deviations)
  double sweep_deg = 180.0; ///< §5.2.1: total rotation (at most 60 views)
  int sequences = 3;        ///< rotations about the first `sequences` PCA axes (thesis: 1)
  bool stop_rule = true;    ///< §5.2.7: stop a sequence when new views add no new 3D points
  int stop_block = 10;      ///< views added between two stop-rule checks
  double stop_new_fraction = 0.01;  ///< "no new points": fewer than this fraction of the cloud is new
  ContourSymmetryOptions symmetry = accurate_symmetry_defaults();  ///< contour smoothing 3 px
  RowSampleOptions rows;
  MatchingOptions matching;  ///< first_link_px <= 0: computed from the scene
  double max_residual_px = 1.0;   ///< reprojection error allowed per observation
  double min_span_deg = 30.0;     ///< views of a bundle must span at least this angle
  double merge_px = 1.5;          ///< second pass: bundles of one row whose points are this close
  int mls_iterations = 3;         ///< §5.2.5
  double mls_radius_px = 4.0;     ///< §5.2.5: "proportional to the distance of two adjacent pixels"
  double node_spacing = 0.5;      ///< x median thickness
  double link_px = 3.0;           ///< points this close (pixels) link their nodes
  double loop_length = 6.0;       ///< x thickness: shortest cycle accepted as a loop (> 2 pi)
  double prune_length = 2.0;      ///< x thickness: shorter leaf branches are pruned
  double bridge_length = 3.0;     ///< x thickness: components this close are joined
  double gap_length = 8.0;        ///< x thickness (the two leaves' geometric mean): facing leaves this close get a curve
  /// x thickness: a leaf is joined to the branch it points at only this close (a branch stops
  /// about a joint's thickness short of it; farther, the nearest inside bridge decides)
  double join_length = 4.0;
  double join_inside_fraction = 0.95;  ///< added curves: at least this fraction inside the shape
  int smoothing_iterations = 10;  ///< Taubin lambda/mu pairs on the final polylines
  void validate() const;          ///< @throws InvalidInputError
};

struct AccurateSkeletonStats {
  int views = 0;                      ///< silhouettes rendered (all sequences)
  std::vector<int> views_per_sequence;
  long long symmetry_points = 0;      ///< SLS points found
  long long unique_points = 0;        ///< Eq. 4.4 passed
  long long occlusion_free_points = 0;  ///< Eq. 4.3 passed
  long long kept_points = 0;          ///< unique and occlusion-free
  long long row_samples = 0;
  int bundles = 0;                    ///< after matching (>= min_observations)
  int cloud_points = 0;               ///< back-projected points kept
  int outside_points = 0;             ///< back-projected points dropped: outside the shape
  int loops_closed = 0;
  int pruned_branches = 0;
  int bridges = 0;
  int gaps_closed = 0;                ///< leaf pairs joined across an occlusion gap
  int leaves_joined = 0;              ///< leaves joined to the branch they point at
};

struct AccurateSkeletonResult {
  SkeletonGraph graph;
  Eigen::MatrixX3d cloud;       ///< back-projected points (§5.2.3), before MLS
  Eigen::VectorXd cloud_radius; ///< their thickness (§5.2.4)
  AccurateSkeletonStats stats;
  StageTimes times;
};

/// Least-squares intersection of rays (origin o_i, unit direction d_i), Eq. 5.7-5.8.
/// @throws InvalidInputError for fewer than two rays or sizes that differ.
Vec3 intersect_rays(const std::vector<Vec3>& origins, const std::vector<Vec3>& directions);

/// The cameras of one sequence: rotations about `axis` through `center`, views looking along
/// cos(t) f + sin(t) g (f, g completing the axis to an orthonormal frame), image up = axis,
/// so every 3D point keeps its row in every view (a rectified sequence, §5.2.2).
std::vector<render::OrthoCamera> rotation_sequence(const Vec3& axis, const Vec3& center, double pixel_size,
                                                   int resolution, double step_deg, int n_views);

/// What the curve stage may know of the shape (both optional).
struct ShapeConstraints {
  /// Fraction of segment a-b inside the shape. Given, every curve the stage adds (gaps,
  /// joins, bridges, loops) must be at least `join_inside_fraction` inside, and leaves may be
  /// joined to the branch they point at; empty, only the cloud's own geometry decides.
  std::function<double(const Vec3&, const Vec3&)> inside_fraction;
  /// Whether a point is inside the shape. Given, the curves that close occlusion gaps (seen in
  /// no view) are centred in the shape's cross-section (see the deviations).
  std::function<bool(const Vec3&)> inside;
  int max_loops = -1;  ///< loops of the shape (genus of a closed manifold); -1: unknown, no limit
};

/// Curves from a point cloud with thickness (§5.2.5 and the deviations above). `pixel` is
/// the world size of one pixel. Fills `stats` loops_closed, pruned_branches, bridges,
/// gaps_closed, leaves_joined.
SkeletonGraph curves_from_cloud(const Eigen::MatrixX3d& points, const Eigen::VectorXd& radius, double pixel,
                                const AccurateSkeletonOptions& options, AccurateSkeletonStats* stats = nullptr,
                                const ShapeConstraints& shape = {});

/// Runs the method on a triangle mesh.
/// @throws InvalidInputError for invalid options, an empty mesh or a mesh without faces.
AccurateSkeletonResult compute_accurate_skeleton(const TriMesh& shape, const AccurateSkeletonOptions& options = {},
                                                 const ProgressCallback& progress = {});

/// Maximal-ball reconstruction (Fig. 5.15): one icosphere (`levels` subdivisions) per node
/// with a positive radius.
TriMesh maximal_balls(const SkeletonGraph& graph, int levels = 1);

}  // namespace polyskel::skeleton
