// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/png_io.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "polyskel/core/atomic_file.h"
#include "polyskel/core/error.h"

namespace polyskel::render {

namespace {

constexpr std::array<std::uint8_t, 8> kSignature = {137, 80, 78, 71, 13, 10, 26, 10};

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

std::uint32_t get_u32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

void put_chunk(std::vector<std::uint8_t>& out, const char type[4], const std::vector<std::uint8_t>& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + start, static_cast<uInt>(out.size() - start));
  put_u32(out, static_cast<std::uint32_t>(crc));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
  if (image.empty()) throw InvalidInputError("encode_png: empty image");
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  // Filter "up" (type 2): smooth renders compress several times better than unfiltered.
  std::vector<std::uint8_t> raw((stride + 1) * static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    std::uint8_t* row = raw.data() + static_cast<std::size_t>(y) * (stride + 1);
    row[0] = 2;
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const std::uint8_t above = y > 0 ? image(x, y - 1)[static_cast<std::size_t>(c)] : 0;
        row[1 + 3 * x + c] = static_cast<std::uint8_t>(image(x, y)[static_cast<std::size_t>(c)] - above);
      }
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK)
    throw InternalError("encode_png: zlib compress2 failed");
  packed.resize(packed_size);

  std::vector<std::uint8_t> out(kSignature.begin(), kSignature.end());
  std::vector<std::uint8_t> header;
  put_u32(header, static_cast<std::uint32_t>(image.width));
  put_u32(header, static_cast<std::uint32_t>(image.height));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive filters, no interlace
  put_chunk(out, "IHDR", header);
  put_chunk(out, "IDAT", packed);
  put_chunk(out, "IEND", {});
  return out;
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  const std::vector<std::uint8_t> bytes = encode_png(image);
  write_file_atomically(
      path, [&](std::ostream& os) { os.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())); },
      /*binary=*/true);
}

RgbImage decode_png(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  const auto fail = [&](const std::string& what) { return IoError(name, "PNG: " + what); };
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature.data(), 8) != 0) throw fail("bad signature");
  std::size_t pos = 8;
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> packed;
  bool ended = false;
  while (!ended) {
    if (pos + 12 > bytes.size()) throw fail("truncated chunk");
    const std::uint32_t length = get_u32(bytes.data() + pos);
    if (length > bytes.size() - pos - 12) throw fail("truncated chunk");
    const std::uint8_t* type = bytes.data() + pos + 4;
    const std::uint8_t* data = type + 4;
    const uLong crc = crc32(0L, type, static_cast<uInt>(length + 4));
    if (crc != get_u32(data + length)) throw fail("bad CRC");
    const std::string tag(reinterpret_cast<const char*>(type), 4);
    if (tag == "IHDR") {
      if (length != 13) throw fail("bad IHDR");
      width = static_cast<int>(get_u32(data));
      height = static_cast<int>(get_u32(data + 4));
      if (data[8] != 8) throw fail("only 8-bit channels are supported");
      if (data[12] != 0) throw fail("interlaced images are not supported");
      channels = data[9] == 0 ? 1 : data[9] == 2 ? 3 : data[9] == 4 ? 2 : data[9] == 6 ? 4 : 0;
      if (channels == 0) throw fail("palette images are not supported");
      if (width <= 0 || height <= 0 || width > (1 << 15) || height > (1 << 15)) throw fail("bad size");
    } else if (tag == "IDAT") {
      packed.insert(packed.end(), data, data + length);
    } else if (tag == "IEND") {
      ended = true;
    }
    pos += 12 + length;
  }
  if (channels == 0) throw fail("no IHDR");
  const std::size_t stride = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  std::vector<std::uint8_t> raw((stride + 1) * static_cast<std::size_t>(height));
  uLongf raw_size = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &raw_size, packed.data(), static_cast<uLong>(packed.size())) != Z_OK ||
      raw_size != raw.size())
    throw fail("corrupt image data");
  std::vector<std::uint8_t> prev(stride, 0), cur(stride);
  RgbImage image(width, height);
  const int bpp = channels;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = raw.data() + static_cast<std::size_t>(y) * (stride + 1);
    const int filter = row[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(bpp) ? cur[i - static_cast<std::size_t>(bpp)] : 0;
      const int b = prev[i];
      const int c = i >= static_cast<std::size_t>(bpp) ? prev[i - static_cast<std::size_t>(bpp)] : 0;
      int predictor = 0;
      switch (filter) {
        case 0: predictor = 0; break;
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: predictor = paeth(a, b, c); break;
        default: throw fail(fmt::format("bad row filter {}", filter));
      }
      cur[i] = static_cast<std::uint8_t>(row[1 + i] + predictor);
    }
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = cur.data() + static_cast<std::size_t>(x) * static_cast<std::size_t>(channels);
      image(x, y) = channels >= 3 ? Rgb8{p[0], p[1], p[2]} : Rgb8{p[0], p[0], p[0]};
    }
    std::swap(prev, cur);
  }
  return image;
}

RgbImage read_png(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string(), "cannot open");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decode_png(bytes, path.string());
}

}  // namespace polyskel::render
