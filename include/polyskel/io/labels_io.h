// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Per-triangle PolyCube labelling files: one integer per triangle, in [0,5] =
/// +X,-X,+Y,-Y,+Z,-Z, whitespace separated (the format of Evocube and validity-first
/// labelling, so their viewers read ours and ours reads theirs).

#include <filesystem>

#include <Eigen/Core>

namespace polyskel::io {

/// Reads a labelling; `expected_count` >= 0 requires exactly that many labels.
/// @throws IoError on non-integers, values outside [0,5] or a wrong count (naming the line).
Eigen::VectorXi read_labels(const std::filesystem::path& path, int expected_count = -1);

/// Writes one label per line, atomically.
void write_labels(const std::filesystem::path& path, const Eigen::VectorXi& labels);

}  // namespace polyskel::io
