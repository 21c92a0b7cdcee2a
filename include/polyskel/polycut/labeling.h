// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// PolyCube labelling conventions, written once. A labelling assigns each triangle one of
/// six signed axes: label l = 2 * axis + (negative ? 1 : 0), so 0=+X, 1=-X, 2=+Y, 3=-Y,
/// 4=+Z, 5=-Z, the convention of Evocube and validity-first labelling.

#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace polyskel::polycut {

/// One label per triangle, values in [0, 6).
using Labeling = Eigen::VectorXi;

inline constexpr int kNumLabels = 6;
/// Label mask with every label allowed (bit l = label l).
inline constexpr std::uint8_t kAllLabels = 0x3f;

/// Axis (0=X, 1=Y, 2=Z) of a label.
constexpr int label_axis(int label) { return label / 2; }
/// +1 or -1.
constexpr int label_sign(int label) { return (label % 2 == 0) ? 1 : -1; }
/// The label of the opposite direction on the same axis.
constexpr int opposite_label(int label) { return label ^ 1; }
constexpr bool are_opposite(int a, int b) { return a != b && label_axis(a) == label_axis(b); }
/// Unit direction of a label.
inline Eigen::Vector3d label_direction(int label) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  d(label_axis(label)) = label_sign(label);
  return d;
}
/// "+X", "-X", ...
inline const char* label_name(int label) {
  static constexpr std::array<const char*, kNumLabels> kNames = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return kNames[static_cast<size_t>(label)];
}

/// The six classic PolyCube colours (RGB): X red, Y green, Z blue; negative directions lighter.
inline std::array<unsigned char, 3> label_color(int label) {
  static constexpr std::array<std::array<unsigned char, 3>, kNumLabels> kColors = {{
      {{214, 48, 49}}, {{250, 160, 150}}, {{39, 160, 70}}, {{160, 225, 150}}, {{45, 90, 220}}, {{155, 180, 255}}}};
  return kColors[static_cast<size_t>(label)];
}

}  // namespace polyskel::polycut
