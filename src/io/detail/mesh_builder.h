// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Private: flat coordinate/index buffers filled by the readers, turned into a TriMesh.

#include <vector>

#include "polyskel/core/types.h"

namespace polyskel::io::detail {

/// Moves xyz triples and index triples into a TriMesh (F empty for a point set).
TriMesh make_mesh(const std::vector<double>& xyz, const std::vector<int>& triangles);

}  // namespace polyskel::io::detail
