// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/render/text_overlay.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>

namespace polyskel::render {

namespace {

constexpr int kGlyphW = 5, kGlyphH = 7, kCellW = 6, kCellH = 8;

// One glyph: 7 rows of 5 bits, most significant bit on the left.
using Glyph = std::array<std::uint8_t, kGlyphH>;

const std::map<char, Glyph>& font() {
  static const std::map<char, Glyph> kFont = {
    {' ', {{0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}}},
    {'#', {{0x0a, 0x0a, 0x1f, 0x0a, 0x1f, 0x0a, 0x0a}}},
    {'%', {{0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}}},
    {'\'', {{0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}}},
    {'(', {{0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}},
    {')', {{0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}}},
    {'*', {{0x00, 0x04, 0x15, 0x0e, 0x15, 0x04, 0x00}}},
    {'+', {{0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}}},
    {',', {{0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}}},
    {'-', {{0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}}},
    {'.', {{0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}}},
    {'/', {{0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}}},
    {'0', {{0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}},
    {'1', {{0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}}},
    {'2', {{0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}}},
    {'3', {{0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}}},
    {'4', {{0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}},
    {'5', {{0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}}},
    {'6', {{0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}},
    {'7', {{0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}}},
    {'8', {{0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}}},
    {'9', {{0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}}},
    {':', {{0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}}},
    {';', {{0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x04, 0x08}}},
    {'<', {{0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}}},
    {'=', {{0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}}},
    {'>', {{0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}}},
    {'?', {{0x0e, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}}},
    {'A', {{0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}}},
    {'B', {{0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}}},
    {'C', {{0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}}},
    {'D', {{0x1c, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1c}}},
    {'E', {{0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f}}},
    {'F', {{0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10}}},
    {'G', {{0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f}}},
    {'H', {{0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}}},
    {'I', {{0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}}},
    {'J', {{0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c}}},
    {'K', {{0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}},
    {'L', {{0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}}},
    {'M', {{0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11}}},
    {'N', {{0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}}},
    {'O', {{0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}}},
    {'P', {{0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10}}},
    {'Q', {{0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d}}},
    {'R', {{0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}}},
    {'S', {{0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}}},
    {'T', {{0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}}},
    {'U', {{0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}}},
    {'V', {{0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04}}},
    {'W', {{0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a}}},
    {'X', {{0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11}}},
    {'Y', {{0x11, 0x11, 0x0a, 0x04, 0x04, 0x04, 0x04}}},
    {'Z', {{0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f}}},
    {'[', {{0x0e, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0e}}},
    {']', {{0x0e, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0e}}},
    {'_', {{0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f}}},
  };
  return kFont;
}

const Glyph& glyph(char c) {
  const auto& f = font();
  const auto it = f.find(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  return it != f.end() ? it->second : f.at('?');
}

Rgb8 mix(Rgb8 a, Rgb8 b, double t) {
  Rgb8 out;
  for (std::size_t c = 0; c < 3; ++c)
    out[c] = static_cast<std::uint8_t>(std::lround((1.0 - t) * a[c] + t * b[c]));
  return out;
}

}  // namespace

std::pair<int, int> text_size(const std::string& text, int scale) {
  return {static_cast<int>(text.size()) * kCellW * scale, kCellH * scale};
}

void draw_text(RgbImage& image, int x, int y, const std::string& text, Rgb8 color, int scale) {
  for (std::size_t k = 0; k < text.size(); ++k) {
    const Glyph& g = glyph(text[k]);
    const int gx = x + static_cast<int>(k) * kCellW * scale;
    for (int r = 0; r < kGlyphH; ++r)
      for (int c = 0; c < kGlyphW; ++c) {
        if (((g[static_cast<std::size_t>(r)] >> (kGlyphW - 1 - c)) & 1) == 0) continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx) {
            const int px = gx + c * scale + sx, py = y + r * scale + sy;
            if (image.contains(px, py)) image(px, py) = color;
          }
      }
  }
}

void fill_rect(RgbImage& image, int x, int y, int w, int h, Rgb8 color, double opacity) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(image.width, x + w), y1 = std::min(image.height, y + h);
  for (int py = y0; py < y1; ++py)
    for (int px = x0; px < x1; ++px) image(px, py) = opacity >= 1.0 ? color : mix(image(px, py), color, opacity);
}

int legend_height(const std::vector<LegendEntry>& entries, int scale) {
  if (entries.empty()) return 0;
  const int line = (kCellH + 4) * scale, pad = 4 * scale;
  return pad * 2 + line * static_cast<int>(entries.size()) - 4 * scale;
}

int color_bar_box_height(int h, int scale) {
  const int pad = 4 * scale, title_h = (kCellH + 4) * scale;
  return h + title_h + 2 * pad + kCellH * scale;
}

int draw_legend(RgbImage& image, int x, int y, const std::vector<LegendEntry>& entries, int scale) {
  if (entries.empty()) return 0;
  const int line = (kCellH + 4) * scale, pad = 4 * scale, swatch = kCellH * scale;
  int text_w = 0;
  for (const auto& e : entries) text_w = std::max(text_w, text_size(e.caption, scale).first);
  const int w = pad * 3 + swatch + text_w;
  const int h = legend_height(entries, scale);
  fill_rect(image, x, y, w, h, {255, 255, 255}, 0.85);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const int ly = y + pad + static_cast<int>(k) * line;
    fill_rect(image, x + pad - scale / 2 - 1, ly - scale / 2 - 1, swatch + scale + 2, swatch + scale + 2, {60, 60, 60});
    fill_rect(image, x + pad, ly, swatch, swatch, entries[k].color);
    draw_text(image, x + 2 * pad + swatch, ly, entries[k].caption, {20, 20, 20}, scale);
  }
  return h;
}

int draw_color_bar(RgbImage& image, int x, int y, int h, double lo, double hi, const std::string& title,
                   Rgb8 (*color_of)(double), int scale) {
  const int bar_w = 6 * scale, pad = 4 * scale;
  const std::array<double, 3> ticks = {hi, 0.5 * (lo + hi), lo};
  int label_w = 0;
  for (double t : ticks) label_w = std::max(label_w, text_size(fmt::format("{:.2f}", t), scale).first);
  const int title_w = text_size(title, scale).first;
  const int w = std::max(pad * 3 + bar_w + label_w, title_w + 2 * pad);
  const int title_h = (kCellH + 4) * scale;
  fill_rect(image, x, y, w, color_bar_box_height(h, scale), {255, 255, 255}, 0.85);
  draw_text(image, x + pad, y + pad, title, {20, 20, 20}, scale);
  const int by = y + pad + title_h + kCellH * scale / 2;
  fill_rect(image, x + pad - 1, by - 1, bar_w + 2, h + 2, {60, 60, 60});
  for (int r = 0; r < h; ++r) {
    const double t = h > 1 ? 1.0 - static_cast<double>(r) / (h - 1) : 0.5;
    fill_rect(image, x + pad, by + r, bar_w, 1, color_of(t));
  }
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const int ty = by + static_cast<int>(k) * (h - 1) / 2;
    fill_rect(image, x + pad + bar_w, ty, pad / 2, std::max(1, scale / 2), {20, 20, 20});
    draw_text(image, x + 2 * pad + bar_w, ty - kCellH * scale / 2, fmt::format("{:.2f}", ticks[k]), {20, 20, 20},
              scale);
  }
  return w;
}

}  // namespace polyskel::render
