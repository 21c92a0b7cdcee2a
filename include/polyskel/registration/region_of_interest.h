// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Candidate regions of interest (ROIs) for pose registration: connected vertex sets whose
/// Gaussian curvature is (nearly) the same in both poses, i.e. parts that moved rigidly.
///
/// References:
/// - M. Livesu, PhD thesis, Appendix A.3, Eq. A.1-A.4 (seeds V_kappa, one-ring growing under
///   sigma, sigma from the 80% least-deviating vertices, ROI area).
/// - M. Livesu, R. Scateni. "Pose Registration of Animated Shapes" (WSCG 2013, [LS13b]).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "polyskel/core/types.h"

namespace polyskel::registration {

struct RoiOptions {
  /// Factor of Eq. A.3: sigma = sigma_factor * max deviation over LD. Thesis: 0.2.
  double sigma_factor = 0.2;
  /// |LD| / #V in Eq. A.3: the fraction of least-deviating vertices. Thesis: 80%.
  double low_deviation_fraction = 0.8;
  /// epsilon of Eq. A.1 (seed tolerance on |kappa - kappa'|, 1/length^2). The thesis gives no
  /// value; unset means epsilon = sigma, so a seed passes the same bound its ROI grows under.
  std::optional<double> seed_tolerance;
  /// Lower bound on sigma (and on the default epsilon) as a fraction of the mean |kappa_G|
  /// of the two poses. Beyond the thesis: when the poses differ by a pure rigid motion every
  /// deviation is round-off and Eq. A.3 gives a sigma of the same size, so growing would
  /// stop at random; the floor keeps exact copies in one ROI. Default 1e-6.
  double sigma_floor_rel = 1e-6;

  void validate() const;  ///< @throws InvalidInputError naming the field
};

struct RoiCandidate {
  std::vector<int> vertices;  ///< ascending vertex indices
  double area = 0.0;          ///< sum of the source's mixed vertex areas (Eq. A.4)
};

struct RoiCandidates {
  Eigen::VectorXd deviation;   ///< |kappa_G(v_i) - kappa_G(v'_i)| per vertex
  Eigen::VectorXd area;        ///< mixed vertex area of the source
  double sigma = 0.0;          ///< growing threshold used (Eq. A.3, after the floor)
  double epsilon = 0.0;        ///< seed tolerance used (Eq. A.1)
  int n_seeds = 0;             ///< #V_kappa
  double total_area = 0.0;     ///< sum of `area` (the source's surface area)
  /// Disjoint candidate ROIs of at least 3 vertices, largest area first (ties: the one whose
  /// seed comes first).
  std::vector<RoiCandidate> candidates;
  int n_small_candidates = 0;  ///< ROIs of 1 or 2 vertices (too small for a rigid fit), not listed
};

/// Finds the candidate ROIs of two poses with identical connectivity (source.F == target.F).
/// Growing (Eq. A.2): a ROI vertex whose neighbours' mean deviation is <= sigma adds its whole
/// one-ring; seeds (Eq. A.1) are visited in index order and a vertex belongs to the first ROI
/// that reaches it. Deterministic, parallel where it pays.
/// @throws InvalidInputError when the connectivity differs or the options are invalid.
RoiCandidates find_roi_candidates(const TriMesh& source, const TriMesh& target,
                                  const RoiOptions& options = {});

}  // namespace polyskel::registration
