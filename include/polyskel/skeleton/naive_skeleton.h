// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The naive perception-based curve-skeleton: medial axes of silhouettes back-projected by
/// scanline matching into a voting grid, cleaned with the visual hull, spanned by an ordered
/// region-growing tree and reduced by topological operations on zones of influence.
///
/// References: thesis ch. 4 and §5.1 (§5.1.1-§5.1.5); M. Livesu, F. Guggeri, R. Scateni,
/// "Reconstructing the curve-skeletons of 3D shapes using the visual hull", IEEE TVCG 18(11),
/// 2012 [LGS12]; ORG after Y. Yim, C. Chen, S. Sheu, "Ordered region growing", 2000 [YCS00];
/// zones of influence after [SSdBA10].
///
/// Pipeline (each step names its source):
///  1. PCA pre-alignment (§5.1.2): first camera along the least principal axis, image up along
///     the greatest (area-weighted moments for meshes, so tessellation does not matter).
///  2. Cameras (§5.1.1): the 21 directions of a once-subdivided icosahedron's upper hemisphere
///     (42 vertices = 21 antipodal pairs; silhouettes of d and -d coincide). Each is paired with
///     a perpendicular camera along the least principal component of its silhouette, and the
///     pair shares the silhouette's major axis as the image y axis, so both images are
///     rectified (Eq. 5.1): camera 1 sees (x', y'), camera 2 sees (-z', y').
///  3. DT-based medial axis of every silhouette (§5.1.1, [SdB94]; see image_tools.h).
///  4. Scanline matching (Eq. 5.2-5.3): every medial pixel of row y in image 1 with every one
///     of row y in image 2 gives the point (p, y, k); it votes its voxel (Eq. 5.4) and lowers
///     the voxel radius to min(DT_front, DT_side) (Eq. 5.5).
///  5. Visual-hull cleaning (§5.1.3): a voxel whose centre projects outside any silhouette gets
///     no vote.
///  6. ORG maximum spanning tree (§5.1.3): grown from the most voted voxel, always expanding
///     the most voted boundary voxel. "Most voted" counts the distinct stereo pairs that voted
///     a voxel first, then the votes: one pair's many-to-many matches along a scanline
///     parallel to a branch can give a voxel hundreds of votes that no other view confirms.
///  7. Topology recovery (§5.1.4), in the thesis' order: perceptual core extraction (prune a
///     terminal branch when its leaf's zone of influence meets its joint's), branch collapsing
///     (merge adjacent joints whose zones meet; barycentre, minimum radius), loop recovery
///     (close a loop where the tree was cut, when the path between the two sides has a point
///     whose zone meets neither side's zone).
///  8. Laplacian smoothing keeping leaves and joints (§5.1.4).
///
/// Deviations (all documented in docs/skeleton.md):
///  - The ORG tree spans every voxel of the visual hull, voted or not, with votes as priority;
///    unvoted leaves are then pruned. Unvoted voxels thus only ever connect voted regions,
///    which is the intent of §5.1.3 ("low-valued ones should only be considered for connecting
///    different high-valued regions") and keeps one tree per visual-hull component even where
///    the medial axes leave a gap. Unvoted connectors take the radius of the nearest voted node.
///  - Loop candidates are the pairs of visual-hull voxels that are grid neighbours but not tree
///    neighbours (where the maximum spanning tree cut a cycle), mapped to the skeleton nodes
///    they were pruned or collapsed into. The ZI test is §5.1.4's; among the cuts that pass it,
///    the longest cycles are closed first, and no more than the shape's number of tunnels: the
///    genus of a closed manifold part, otherwise the first Betti number of the voxelised hull
///    (from its Euler characteristic).
///  - For triangle meshes, hull voxels more than a voxel away from the solid (parity of the
///    surface crossings along the grid columns, where they are even) are dropped too: the visual
///    hull's extra volume in concavities (§5.1.7) otherwise carries branches outside the shape.
///  - Visual-hull membership tolerates half a voxel diagonal (silhouettes dilated by that), so
///    features thinner than a voxel stay connected in the grid.
///  - Node positions are the mean of the points that voted their voxel (sub-voxel accuracy).
///  - A mesh made of several connected parts (after welding coincident vertices) is skeletonized
///    part by part, with the whole model's pixel and voxel sizes, so each part gets its own
///    connected skeleton even where parts overlap in every view (interlocked rings); parts
///    nested inside another part are rendered with it; a triangle soup (many tiny parts) is
///    processed as one shape.

#include <cstdint>
#include <vector>

#include "polyskel/core/progress.h"
#include "polyskel/core/timer.h"
#include "polyskel/core/types.h"
#include "polyskel/render/point_splatting.h"
#include "polyskel/skeleton/image_tools.h"
#include "polyskel/skeleton/skeleton_graph.h"

namespace polyskel::skeleton {

struct NaiveSkeletonOptions {
  int resolution = 512;  ///< silhouettes are resolution x resolution pixels (§5.1.5: 512)
  int grid = 128;        ///< voxels on the longest side of the aligned bounding box (§5.1.5: 128)
  int hemisphere_subdivisions = 1;  ///< icosahedron subdivisions: 1 gives the thesis' 21 views
  double margin = 0.05;             ///< empty image border, fraction of the image side
  int pca_resolution = 128;         ///< provisional silhouette used for the pair's 2D PCA (§5.1.1)
  MedialAxisOptions medial_axis;    ///< 2D medial axis (§5.1.1, [SdB94])
  render::PointSilhouetteOptions point_silhouette;  ///< point clouds (§5.1.5)
  /// Meshes: closing radius (pixels) applied to each silhouette against pinholes left by noisy
  /// or sliver triangles that miss every pixel centre (0: off). Not in the thesis (a GPU
  /// rasterizer has the same sampling; its noise tests had no such holes).
  int mesh_closing_px = 0;
  /// Meshes: each silhouette's boundary is smoothed (smooth_mask: Gaussian blur, threshold 1/2)
  /// with sigma = silhouette_smoothing voxels of the voting grid before its medial axis (0: off).
  /// Not in the thesis. Detail narrower than a voxel cannot be told apart by the grid, but on a
  /// noisy surface (Table 5.1) it gives every silhouette a fringe of spikes whose medial spurs
  /// vote consistently near the hull surface.
  double silhouette_smoothing = 0.0;
  /// Meshes: noisy surfaces (Table 5.1, Fig. 5.10) are told by how the roughness of their
  /// silhouettes grows with scale. boundary_roughness(sigma) is the mean distance the boundary
  /// moves under a Gaussian smoothing of sigma pixels; take sigma = max(1 px, half the mean edge
  /// length) and the medians over the views of the roughness at sigma and at 2 sigma. A smooth
  /// (or finely tessellated) boundary moves by its curvature times sigma^2 / 2: the ratio
  /// fine / coarse is about 1/4 (measured 0.15-0.29 on the shared meshes and the 10x decimated
  /// horse). Spikes narrower than sigma (vertex noise, at the scale of the edges) are removed at
  /// both scales alike: the ratio tends to 1 (0.45-0.63 with Gaussian noise of 0.25%-1% of the
  /// diagonal on the horse, camel, dog, elk). When the ratio exceeds noise_ratio (and the fine
  /// roughness noise_min_roughness pixels, so that staircase aliasing alone never counts), the
  /// part's silhouettes are smoothed with noise_smoothing * 2 sigma before their medial axes, and
  /// the perceptual core extraction also prunes a terminal branch whose end point stands out of
  /// its joint's zone by less than noise_prune times the coarse roughness (the noise's reach:
  /// such a tip lies within the noise of the contour). Otherwise nothing changes (the shared
  /// meshes give byte-identical skeletons). 0 disables. Not in the thesis, whose noise tests
  /// (Fig. 5.10) show no spurs; ours gave 36 leaves on the noisy horse (clean: 7) without it.
  double noise_ratio = 0.36;
  double noise_min_roughness = 0.02;  ///< pixels; see noise_ratio
  double noise_smoothing = 0.75;      ///< smoothing sigma in units of 2 sigma; see noise_ratio
  double noise_prune = 6.0;           ///< pruning slack in units of the coarse roughness; see noise_ratio
  /// Noisy meshes: before any silhouette smoothing, the surface itself is smoothed (uniform
  /// Laplacian steps, detail::laplacian_smooth_vertices) until its estimated vertex noise
  /// (detail::vertex_noise_sigma) is averaged down to noise_residual pixels, and the silhouettes
  /// are drawn again; the silhouette smoothing and pruning slack above then follow the roughness
  /// measured on them (what is left of the noise). Reason: a noisy surface's silhouette is the union of its spikes, so every part
  /// swells by the noise's reach and gaps narrower than twice that close (the horse's ears, about
  /// two noise deviations thick, merged into one); smoothing the silhouettes cannot undo a merge,
  /// averaging the vertices removes the spikes before they are drawn. 0: off (the default).
  /// Opt-in (`--noise-residual 0.35`): it brings the noisy horse (sigma 0.5% of the diagonal, four
  /// noise seeds) from 4.3-13.3% to 1.45-1.77% of the diagonal, but the noisy capsule of the tests
  /// (256 px, grid 64) then forks at its caps (4 leaves for 2; 9 at 0.25 px): measured in
  /// docs/skeleton.md, session 9. Not in the thesis.
  double noise_residual = 0.0;
  /// Point clouds: holes of a silhouette narrower than hole_scale sample spacings (diameter
  /// 2 * hole_scale) are gaps between samples and are filled. Holes narrower than a voxel are
  /// filled on every silhouette. Not in the thesis (its closing alone; §5.1.5 notes that the
  /// element must follow the density).
  double hole_scale = 3.0;
  /// Zones of influence are balls of radius zone_scale * r (§5.1.4 uses the maximal ball: 1).
  double zone_scale = 1.0;
  /// A voxel voted by fewer stereo pairs is not consistent across views (§5.1: spurious matches
  /// "will be inconsistent along the views"): it may connect branches but never end one.
  int min_views = 2;
  /// Visual-hull components with fewer voxels than this fraction of the largest are dropped
  /// (outliers, sampling debris; a connected part gives one component). Not in the thesis.
  double min_component_fraction = 0.01;
  /// Node radii (the zones of influence of §5.1.4 and the output radii): the distance from the
  /// voxel to the boundary of the (carved) visual hull, an exact 3D distance transform on the
  /// grid, i.e. the maximal ball of §5.1.2 measured in 3D. false: Eq. 5.5, the minimum of the
  /// two silhouette thicknesses over the voxel's votes, which spurious many-to-many matches
  /// make too small (noisy silhouettes: every spur survives the core extraction) and parts
  /// overlapping in every view too large. Off by default: measured worse on the noisy horse
  /// (103 leaves instead of 63: noisy surfaces make the carved hull porous) and on the 10x
  /// decimated one (Hausdorff 5.5% instead of 4.1% of the diagonal).
  bool hull_radii = false;
  bool recover_loops = true;     ///< loop recovery of §5.1.4 (off: a forest)
  /// After the topology recovery, each terminal branch is cut back to the farthest node whose
  /// zone of influence (§5.1.4) contains the zones of all the nodes between it and the leaf
  /// (|p_i - p_k| + r_i <= r_k, within one voxel diagonal): those nodes show nothing of the
  /// shape that zone does not (the thesis' perceptual argument, applied inside a branch). They
  /// are the medial axis running into one corner of a blunt end, a corner that the tessellation
  /// picks (the hooves of the decimated horse). Not in the thesis.
  bool trim_tips = true;
  bool carve_solid = true;       ///< meshes: drop hull voxels outside the solid (see above)
  /// Point clouds: drop hull voxels outside the solid the samples bound, the closing of their
  /// voxels by hole_scale / 2 spacings plus the cavity it encloses (the samples are opaque points
  /// of a closed surface; the analogue of carve_solid). Kept off when the closing does not
  /// enclose a cavity (a scan hole). Not in the thesis. Off by default: measured mixed (right
  /// inside fractions on closed uniform clouds, but the closing fills tunnels narrower than
  /// its reach, e.g. kitten_cgal loses its loop; docs/skeleton.md, session 8).
  bool cloud_solid = false;
  /// Point clouds: loop recovery (§5.1.4) keeps a closure only when its loop goes around a hole
  /// of some view's silhouette that the loops already kept do not go around (independent over
  /// Z2): a tunnel of the shape is seen through in some view; loops of the visual hull that no
  /// view sees through (the intersection of the views' extrusions leaves such small tunnels) and
  /// second loops around the same hole are not closed.
  bool cloud_loop_holes = true;
  SmoothingOptions smoothing;    ///< final Laplacian smoothing (§5.1.4)
  bool split_parts = true;       ///< skeletonize each connected part on its own (see above)
  void validate() const;         ///< @throws InvalidInputError naming the field
};

struct NaiveSkeletonStats {
  int parts = 0;             ///< parts skeletonized
  int views = 0;             ///< camera pairs per part
  int silhouettes = 0;       ///< silhouettes rendered in total (provisional ones excluded)
  std::int64_t votes = 0;    ///< back-projected points (Eq. 5.3)
  int voted_voxels = 0;      ///< voxels with votes after visual-hull cleaning
  int hull_voxels = 0;       ///< voxels inside the visual hull
  int tree_nodes = 0;        ///< ORG tree nodes left after pruning unvoted leaves
  int pruned_branches = 0;   ///< perceptual core extraction
  int collapsed_branches = 0;///< branch collapsing
  int loops_closed = 0;      ///< loop recovery
  int trimmed_tips = 0;      ///< terminal branches cut back (trim_tips)
  double roughness_ratio = 0.0; ///< meshes: largest fine / coarse silhouette roughness of a part (see noise_ratio)
  int noisy_parts = 0;       ///< parts detected as noisy (see noise_ratio)
  int denoising_steps = 0;   ///< most surface smoothing steps of a noisy part (see noise_residual)
  double denoised_roughness_ratio = 0.0; ///< largest roughness ratio of a noisy part after its surface smoothing
};

struct NaiveSkeletonResult {
  SkeletonGraph graph;  ///< in the input's coordinates, radii in the same unit
  NaiveSkeletonStats stats;
  StageTimes times;     ///< seconds per stage, summed over parts
};

/// Computes the naive perceptual curve-skeleton of a triangle mesh (any: open, non-manifold,
/// soups) or, when shape.F is empty, of a point cloud.
/// @throws InvalidInputError for non-finite or out-of-range input, fewer than 4 points, an
/// empty visual hull (a flat shape), or bad options.
NaiveSkeletonResult compute_naive_skeleton(const TriMesh& shape, const NaiveSkeletonOptions& options = {},
                                           const ProgressCallback& progress = {});

/// The camera directions of §5.1.1: the upper hemisphere of an icosahedron subdivided
/// `subdivisions` times (one of each antipodal pair), (0, 0, 1) first. 0 -> 6, 1 -> 21, 2 -> 81.
std::vector<Vec3> hemisphere_directions(int subdivisions);

}  // namespace polyskel::skeleton
