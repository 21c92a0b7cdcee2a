// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Per-face colours as PLY stores them (uchar red, green, blue).

#include <Eigen/Core>

namespace polyskel::io {

/// #F x 3 per-face colours, 0..255.
using FaceColors = Eigen::Matrix<unsigned char, Eigen::Dynamic, 3>;

}  // namespace polyskel::io
