// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/png_io.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>

#include "polyskel/core/error.h"

namespace polyskel::render {
namespace {

RgbImage gradient(int w, int h) {
  RgbImage image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      image(x, y) = {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 13),
                     static_cast<std::uint8_t>((x * y) % 251)};
  return image;
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

void put_chunk(std::vector<std::uint8_t>& out, const std::string& type, const std::vector<std::uint8_t>& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  std::vector<std::uint8_t> body(type.begin(), type.end());
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  put_u32(out, static_cast<std::uint32_t>(crc32(0L, body.data(), static_cast<uInt>(body.size()))));
}

// A greyscale+alpha PNG whose rows use filters 0..4 in turn (what other tools write).
std::vector<std::uint8_t> grey_alpha_png(const std::vector<std::vector<std::uint8_t>>& grey) {
  const int h = static_cast<int>(grey.size()), w = static_cast<int>(grey[0].size());
  std::vector<std::uint8_t> raw;
  std::vector<std::uint8_t> prev(static_cast<std::size_t>(2 * w), 0);
  for (int y = 0; y < h; ++y) {
    std::vector<std::uint8_t> row;
    for (int x = 0; x < w; ++x) {
      row.push_back(grey[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)]);
      row.push_back(255);
    }
    const int filter = y % 5;
    raw.push_back(static_cast<std::uint8_t>(filter));
    for (std::size_t i = 0; i < row.size(); ++i) {
      const int a = i >= 2 ? row[i - 2] : 0, b = prev[i], c = i >= 2 ? prev[i - 2] : 0;
      int pred = 0;
      if (filter == 1) pred = a;
      if (filter == 2) pred = b;
      if (filter == 3) pred = (a + b) / 2;
      if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
      }
      raw.push_back(static_cast<std::uint8_t>(row[i] - pred));
    }
    prev = row;
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> packed(size);
  compress(packed.data(), &size, raw.data(), static_cast<uLong>(raw.size()));
  packed.resize(size);
  std::vector<std::uint8_t> png = {137, 80, 78, 71, 13, 10, 26, 10};
  std::vector<std::uint8_t> ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(w));
  put_u32(ihdr, static_cast<std::uint32_t>(h));
  ihdr.insert(ihdr.end(), {8, 4, 0, 0, 0});
  put_chunk(png, "IHDR", ihdr);
  put_chunk(png, "IDAT", packed);
  put_chunk(png, "IEND", {});
  return png;
}

TEST(PngIo, encode_decode_round_trip_is_exact) {
  const RgbImage image = gradient(37, 23);
  const RgbImage back = decode_png(encode_png(image));
  ASSERT_EQ(back.width, image.width);
  ASSERT_EQ(back.height, image.height);
  EXPECT_EQ(back.pixels, image.pixels);
}

TEST(PngIo, file_round_trip) {
  const auto path = std::filesystem::temp_directory_path() / "polyskel_png_io_test.png";
  const RgbImage image = gradient(64, 48);
  write_png(path, image);
  EXPECT_EQ(read_png(path).pixels, image.pixels);
  std::filesystem::remove(path);
}

TEST(PngIo, decodes_all_row_filters_and_grey_alpha) {
  std::vector<std::vector<std::uint8_t>> grey(10, std::vector<std::uint8_t>(9));
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 9; ++x) grey[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = static_cast<std::uint8_t>(x * 29 + y * 17);
  const RgbImage image = decode_png(grey_alpha_png(grey));
  ASSERT_EQ(image.width, 9);
  ASSERT_EQ(image.height, 10);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 9; ++x) {
      const std::uint8_t g = grey[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
      EXPECT_EQ(image(x, y), (Rgb8{g, g, g})) << x << "," << y;
    }
}

TEST(PngIo, corrupt_files_are_rejected) {
  std::vector<std::uint8_t> bytes = encode_png(gradient(8, 8));
  std::vector<std::uint8_t> bad_crc = bytes;
  bad_crc[20] ^= 1;  // inside IHDR
  EXPECT_THROW(decode_png(bad_crc), IoError);
  std::vector<std::uint8_t> truncated(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2));
  EXPECT_THROW(decode_png(truncated), IoError);
  EXPECT_THROW(decode_png({1, 2, 3}), IoError);
  EXPECT_THROW(encode_png(RgbImage{}), InvalidInputError);
}

}  // namespace
}  // namespace polyskel::render
