// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/perceptual_skeleton.h"

#include <fmt/format.h>

#include "polyskel/core/error.h"

namespace polyskel::skeleton {

SkeletonMethod parse_skeleton_method(const std::string& name) {
  if (name == "naive") return SkeletonMethod::Naive;
  if (name == "accurate") return SkeletonMethod::Accurate;
  throw InvalidInputError(fmt::format("unknown skeleton method '{}' (available: naive, accurate)", name));
}

std::string to_string(SkeletonMethod method) {
  switch (method) {
    case SkeletonMethod::Naive: return "naive";
    case SkeletonMethod::Accurate: return "accurate";
  }
  return "unknown";
}

void SkeletonOptions::validate() const {
  if (method == SkeletonMethod::Accurate)
    accurate.validate();
  else
    naive.validate();
}

SkeletonResult compute_skeleton(const TriMesh& shape, const SkeletonOptions& options,
                                const ProgressCallback& progress) {
  options.validate();
  SkeletonResult result;
  switch (options.method) {
    case SkeletonMethod::Naive: {
      NaiveSkeletonResult r = compute_naive_skeleton(shape, options.naive, progress);
      result.graph = std::move(r.graph);
      result.times = std::move(r.times);
      result.naive = r.stats;
      break;
    }
    case SkeletonMethod::Accurate: {
      AccurateSkeletonResult r = compute_accurate_skeleton(shape, options.accurate, progress);
      result.graph = std::move(r.graph);
      result.times = std::move(r.times);
      result.accurate = std::move(r.stats);
      break;
    }
  }
  result.graph_stats = compute_stats(result.graph);
  return result;
}

}  // namespace polyskel::skeleton
