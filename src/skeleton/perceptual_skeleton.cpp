// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/perceptual_skeleton.h"

#include <fmt/format.h>

#include "polyskel/core/error.h"

namespace polyskel::skeleton {

SkeletonMethod parse_skeleton_method(const std::string& name) {
  if (name == "naive") return SkeletonMethod::Naive;
  throw InvalidInputError(fmt::format("unknown skeleton method '{}' (available: naive)", name));
}

std::string to_string(SkeletonMethod method) {
  switch (method) {
    case SkeletonMethod::Naive: return "naive";
  }
  return "unknown";
}

void SkeletonOptions::validate() const { naive.validate(); }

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
  }
  result.graph_stats = compute_stats(result.graph);
  return result;
}

}  // namespace polyskel::skeleton
