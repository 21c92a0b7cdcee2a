// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The skeleton module's pipeline header: one call that runs the chosen perception-based
/// method (thesis ch. 5). Today: the naive method of §5.1 (naive_skeleton.h); the accurate
/// method of §5.2 (accurate_skeleton.h) as SkeletonMethod::Accurate.

#include <string>

#include "polyskel/skeleton/accurate_skeleton.h"
#include "polyskel/skeleton/naive_skeleton.h"

namespace polyskel::skeleton {

enum class SkeletonMethod {
  Naive,     ///< §5.1, [LGS12]: medial axes + voting grid + visual hull + ORG + topology recovery
  Accurate,  ///< §5.2, [LS13a]: filtered SLS of occluding contours + bundles + back-projection (meshes only)
};

/// Parses "naive" or "accurate". @throws InvalidInputError for an unknown name.
SkeletonMethod parse_skeleton_method(const std::string& name);
std::string to_string(SkeletonMethod method);

struct SkeletonOptions {
  SkeletonMethod method = SkeletonMethod::Naive;
  NaiveSkeletonOptions naive;
  AccurateSkeletonOptions accurate;
  void validate() const;
};

struct SkeletonResult {
  SkeletonGraph graph;
  SkeletonStats graph_stats;  ///< compute_stats(graph)
  StageTimes times;           ///< seconds per stage
  NaiveSkeletonStats naive;   ///< method statistics (naive)
  AccurateSkeletonStats accurate;  ///< method statistics (accurate)
};

/// Runs the chosen method. @throws InvalidInputError (see the method's header).
SkeletonResult compute_skeleton(const TriMesh& shape, const SkeletonOptions& options = {},
                                const ProgressCallback& progress = {});

}  // namespace polyskel::skeleton
