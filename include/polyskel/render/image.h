// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// A minimal row-major 2D image, the pixel container of the renderer and of the 2D tools.
/// Row 0 is the top of the picture; pixel (x, y) covers [x, x+1] x [y, y+1] in image
/// coordinates and its centre is (x + 0.5, y + 0.5).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace polyskel::render {

template <class T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> pixels;  ///< width * height values, row-major (index y * width + x)

  Image() = default;
  Image(int w, int h, T value = T{})
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), value) {}

  [[nodiscard]] bool empty() const { return pixels.empty(); }
  [[nodiscard]] bool contains(int x, int y) const {
    return x >= 0 && y >= 0 && x < width && y < height;
  }
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
  T& operator()(int x, int y) { return pixels[index(x, y)]; }
  const T& operator()(int x, int y) const { return pixels[index(x, y)]; }
  /// The value at (x, y), or `outside` when (x, y) is not in the image.
  [[nodiscard]] T at_or(int x, int y, T outside) const {
    return contains(x, y) ? (*this)(x, y) : outside;
  }
};

using MaskImage = Image<std::uint8_t>;    ///< binary image: 0 background, 1 foreground
using LayerImage = Image<std::uint16_t>;  ///< per-pixel counts (layer count Phi)
using FloatImage = Image<float>;          ///< depth, distance transform
using IndexImage = Image<std::int32_t>;   ///< per-pixel face index (-1: none)

/// Number of non-zero pixels.
template <class T>
std::size_t count_nonzero(const Image<T>& image) {
  std::size_t n = 0;
  for (const T& v : image.pixels) n += (v != T{}) ? 1 : 0;
  return n;
}

}  // namespace polyskel::render
