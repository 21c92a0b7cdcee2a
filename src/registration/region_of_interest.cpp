// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/registration/region_of_interest.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "polyskel/core/error.h"
#include "polyskel/registration/pose_registration.h"
#include "registration/detail/curvature.h"
#include "registration/detail/roi.h"

namespace polyskel::registration {

void RoiOptions::validate() const {
  if (!(sigma_factor > 0.0 && std::isfinite(sigma_factor)))
    throw InvalidInputError(fmt::format("RoiOptions.sigma_factor must be > 0, got {}", sigma_factor));
  if (!(low_deviation_fraction > 0.0 && low_deviation_fraction <= 1.0))
    throw InvalidInputError(
        fmt::format("RoiOptions.low_deviation_fraction must be in (0,1], got {}", low_deviation_fraction));
  if (seed_tolerance && !(*seed_tolerance >= 0.0 && std::isfinite(*seed_tolerance)))
    throw InvalidInputError(fmt::format("RoiOptions.seed_tolerance must be >= 0, got {}", *seed_tolerance));
  if (!(sigma_floor_rel >= 0.0 && std::isfinite(sigma_floor_rel)))
    throw InvalidInputError(fmt::format("RoiOptions.sigma_floor_rel must be >= 0, got {}", sigma_floor_rel));
}

namespace {

/// Eq. A.3: sigma_factor x the largest deviation among the LD least-deviating vertices,
/// i.e. the low_deviation_fraction quantile, floored (see RoiOptions::sigma_floor_rel).
double growing_threshold(const Eigen::VectorXd& deviation, double curvature_scale, const RoiOptions& options) {
  const auto n = static_cast<size_t>(deviation.size());
  if (n == 0) return 0.0;
  std::vector<double> sorted(deviation.data(), deviation.data() + n);
  const auto n_low = std::max<size_t>(1, static_cast<size_t>(std::ceil(options.low_deviation_fraction * static_cast<double>(n))));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n_low - 1), sorted.end());
  const double sigma = options.sigma_factor * sorted[n_low - 1];
  return std::max(sigma, options.sigma_floor_rel * curvature_scale);
}

/// Eq. A.2 per vertex: the mean deviation over the one-ring is at most sigma.
std::vector<char> expanding_vertices(const detail::OneRings& rings, const Eigen::VectorXd& deviation,
                                     double sigma) {
  const int n = rings.n_vertices();
  std::vector<char> expands(static_cast<size_t>(n), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 4096), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v < range.end(); ++v) {
      const int begin = rings.offsets[static_cast<size_t>(v)], end = rings.offsets[static_cast<size_t>(v) + 1];
      if (begin == end) continue;
      double sum = 0.0;
      for (int i = begin; i < end; ++i) sum += deviation(rings.neighbours[static_cast<size_t>(i)]);
      expands[static_cast<size_t>(v)] = sum / (end - begin) <= sigma ? 1 : 0;
    }
  });
  return expands;
}

/// Flooding from the seeds in index order; a vertex joins the first ROI that reaches it.
/// Two adjacent expanding vertices always end in the same ROI, so only non-expanding border
/// vertices of a ROI depend on the visiting order (which is fixed). ROIs of fewer than 3
/// vertices cannot drive a rigid fit and are counted but not listed.
std::vector<RoiCandidate> flood(const detail::OneRings& rings, const std::vector<char>& is_seed,
                                const std::vector<char>& expands, const Eigen::VectorXd& area, int& n_small) {
  const int n = rings.n_vertices();
  std::vector<int> owner(static_cast<size_t>(n), -1);
  std::vector<int> queue;
  queue.reserve(static_cast<size_t>(n));
  std::vector<int> sizes;
  std::vector<double> areas;
  for (int seed = 0; seed < n; ++seed) {
    if (!is_seed[static_cast<size_t>(seed)] || owner[static_cast<size_t>(seed)] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    queue.assign(1, seed);
    owner[static_cast<size_t>(seed)] = id;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int v = queue[head];
      if (!expands[static_cast<size_t>(v)]) continue;
      for (int i = rings.offsets[static_cast<size_t>(v)]; i < rings.offsets[static_cast<size_t>(v) + 1]; ++i) {
        const int w = rings.neighbours[static_cast<size_t>(i)];
        if (owner[static_cast<size_t>(w)] >= 0) continue;
        owner[static_cast<size_t>(w)] = id;
        queue.push_back(w);
      }
    }
    sizes.push_back(static_cast<int>(queue.size()));
    double sum = 0.0;  // in BFS order, which is fixed: deterministic
    for (int v : queue) sum += area(v);
    areas.push_back(sum);
  }
  // Order by decreasing area (ties: earlier seed first), then gather the vertex lists in one
  // pass over the owners.
  std::vector<int> order;
  for (int id = 0; id < static_cast<int>(sizes.size()); ++id)
    if (sizes[static_cast<size_t>(id)] >= 3) order.push_back(id);
  n_small = static_cast<int>(sizes.size() - order.size());
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return areas[static_cast<size_t>(a)] > areas[static_cast<size_t>(b)]; });
  std::vector<int> rank(sizes.size(), -1);
  std::vector<RoiCandidate> candidates(order.size());
  for (size_t r = 0; r < order.size(); ++r) {
    rank[static_cast<size_t>(order[r])] = static_cast<int>(r);
    candidates[r].area = areas[static_cast<size_t>(order[r])];
    candidates[r].vertices.reserve(static_cast<size_t>(sizes[static_cast<size_t>(order[r])]));
  }
  for (int v = 0; v < n; ++v) {
    const int id = owner[static_cast<size_t>(v)];
    if (id >= 0 && rank[static_cast<size_t>(id)] >= 0)
      candidates[static_cast<size_t>(rank[static_cast<size_t>(id)])].vertices.push_back(v);
  }
  return candidates;
}

}  // namespace

namespace detail {

RoiCandidates roi_candidates(const OneRings& rings, const GaussianCurvature& source,
                             const GaussianCurvature& target, const RoiOptions& options) {
  options.validate();
  RoiCandidates result;
  result.deviation = (source.curvature - target.curvature).cwiseAbs();
  result.area = source.area;
  result.total_area = source.area.sum();
  const Eigen::Index n = result.deviation.size();
  const double curvature_scale =
      n == 0 ? 0.0 : 0.5 * (source.curvature.cwiseAbs().mean() + target.curvature.cwiseAbs().mean());
  result.sigma = growing_threshold(result.deviation, curvature_scale, options);
  result.epsilon = options.seed_tolerance.value_or(result.sigma);  // Eq. A.1

  std::vector<char> is_seed(static_cast<size_t>(n), 0);
  for (Eigen::Index v = 0; v < n; ++v)
    if (result.deviation(v) <= result.epsilon && rings.offsets[static_cast<size_t>(v)] < rings.offsets[static_cast<size_t>(v) + 1]) {
      is_seed[static_cast<size_t>(v)] = 1;
      ++result.n_seeds;
    }
  const auto expands = expanding_vertices(rings, result.deviation, result.sigma);
  result.candidates = flood(rings, is_seed, expands, result.area, result.n_small_candidates);
  return result;
}

}  // namespace detail

RoiCandidates find_roi_candidates(const TriMesh& source, const TriMesh& target, const RoiOptions& options) {
  options.validate();
  check_same_connectivity(source, target);
  const auto rings = detail::build_one_rings(source);
  GaussianCurvature source_curvature, target_curvature;
  tbb::parallel_invoke([&] { source_curvature = detail::gaussian_curvature(source, rings); },
                       [&] { target_curvature = detail::gaussian_curvature(target, rings); });
  return detail::roi_candidates(rings, source_curvature, target_curvature, options);
}

}  // namespace polyskel::registration
