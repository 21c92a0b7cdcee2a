// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// The skeleton module's pipeline header: one call that runs the chosen perception-based
/// method (thesis ch. 5). Today: the naive method of §5.1 (naive_skeleton.h); the accurate
/// method of §5.2 will be added as SkeletonMethod::Accurate.

#include <string>

#include "polyskel/skeleton/naive_skeleton.h"

namespace polyskel::skeleton {

enum class SkeletonMethod {
  Naive,  ///< §5.1, [LGS12]: medial axes + voting grid + visual hull + ORG + topology recovery
};

/// Parses "naive". @throws InvalidInputError for an unknown name.
SkeletonMethod parse_skeleton_method(const std::string& name);
std::string to_string(SkeletonMethod method);

struct SkeletonOptions {
  SkeletonMethod method = SkeletonMethod::Naive;
  NaiveSkeletonOptions naive;
  void validate() const;
};

struct SkeletonResult {
  SkeletonGraph graph;
  SkeletonStats graph_stats;  ///< compute_stats(graph)
  StageTimes times;           ///< seconds per stage
  NaiveSkeletonStats naive;   ///< method statistics (naive)
};

/// Runs the chosen method. @throws InvalidInputError (see the method's header).
SkeletonResult compute_skeleton(const TriMesh& shape, const SkeletonOptions& options = {},
                                const ProgressCallback& progress = {});

}  // namespace polyskel::skeleton
