// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Colour images and PNG files (8-bit RGB, written with zlib: PNG is zlib-compressed rows
/// behind a filter byte, RFC 2083). The reader accepts the non-interlaced 8-bit greyscale, RGB
/// and RGBA files any tool writes (all five row filters), which is all the tests and the
/// viewer's screenshots need.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "polyskel/render/image.h"

namespace polyskel::render {

using Rgb8 = std::array<std::uint8_t, 3>;
using RgbImage = Image<Rgb8>;  ///< 8-bit RGB picture, row 0 on top

/// The PNG file bytes of `image` (colour type 2, filter "up" on every row, zlib level 6).
/// @throws InvalidInputError for an empty image.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

/// Writes `image` as a PNG, atomically. @throws IoError when the file cannot be written.
void write_png(const std::filesystem::path& path, const RgbImage& image);

/// Decodes PNG bytes (alpha is dropped, grey replicated). @throws IoError naming `name` on
/// anything else (bad signature or CRC, 16-bit, palette, interlaced, truncated data).
RgbImage decode_png(const std::vector<std::uint8_t>& bytes, const std::string& name = "<memory>");

/// Reads a PNG file. @throws IoError
RgbImage read_png(const std::filesystem::path& path);

}  // namespace polyskel::render
