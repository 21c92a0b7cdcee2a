// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Scanline matching of symmetry points along a rectified sequence of silhouettes (thesis
/// §5.2.2, Eq. 5.6): observations in consecutive views, on the same row, at most delta pixels
/// apart form bundles (the observations of one 3D symmetry point).
///
/// Row samples (deviation, needed for sub-pixel rows): the kept SLS points of a view are
/// turned into one observation per (row, axis crossing): every kept point within one pixel of
/// a row centre is slid along its local axis direction onto the row centre, and the slid
/// points of a row are grouped into runs (gaps > `run_gap_px` split runs); a run gives the mean
/// column and the mean thickness. Axes leaning closer than `min_row_angle_deg` to the rows
/// give no sample (their crossing with the row is ill-defined).
///
/// Matching (deviation): Eq. 5.6's delta (2 px) bounds the difference between an observation
/// and the column predicted from the bundle's last two observations (constant column
/// velocity); the first link of a bundle allows `first_link_px` (the largest displacement a
/// point inside the image can make between two views). Each observation joins at most one
/// bundle, the nearest prediction first.

#include <vector>

#include "polyskel/skeleton/contour_symmetry.h"

namespace polyskel::skeleton {

struct RowSample {
  int view = 0;               ///< index of the view in the sequence
  int row = 0;                ///< image row (pixel centre at row + 0.5)
  double column = 0.0;        ///< sub-pixel image column of the axis crossing
  double thickness_px = 0.0;  ///< mean DT of the run (§5.2.4)
  int support = 0;            ///< SLS points in the run
};

struct RowSampleOptions {
  double min_row_angle_deg = 25.0;  ///< axes closer to horizontal give no sample
  double run_gap_px = 1.5;          ///< gap that splits a row's points into runs
  double max_run_px = 4.0;          ///< longer runs are ambiguous and dropped
  void validate() const;            ///< @throws InvalidInputError
};

/// One observation per (row, axis crossing) from the unique, occlusion-free points.
std::vector<RowSample> row_samples(const ContourSymmetry& symmetry, int view, int height,
                                   const RowSampleOptions& options = {});

struct MatchingOptions {
  double delta_px = 2.0;        ///< Eq. 5.6 (default 2 pixels), applied after prediction
  double first_link_px = 15.0;  ///< window of a bundle's first link (set from the scene)
  int min_observations = 3;     ///< §5.2.3: smaller bundles are dropped
  void validate() const;        ///< @throws InvalidInputError
};

/// A bundle: indices into the sample list, one per view, in view order.
using Bundle = std::vector<int>;

/// First matching pass of §5.2.2 over `samples` (any order; views 0..n-1 are consecutive).
/// Bundles with fewer than min_observations samples are dropped.
std::vector<Bundle> match_bundles(const std::vector<RowSample>& samples, const MatchingOptions& options = {});

}  // namespace polyskel::skeleton
