// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// Labels, legends and colour bars drawn into pictures with a built-in 5x7 pixel font
/// (digits, letters shown in capitals, and . , : ; - + = % / ( ) [ ] _ < > ' # * ?), so
/// pictures need no font library. Each glyph cell is 6x8 font pixels; `scale` multiplies it.

#include <string>
#include <utility>
#include <vector>

#include "polyskel/render/png_io.h"

namespace polyskel::render {

/// Width and height in pixels of `text` drawn at `scale` (one line; '\n' is not special).
std::pair<int, int> text_size(const std::string& text, int scale);

/// Draws `text` with its top-left corner at (x, y); pixels outside the image are skipped.
/// Characters without a glyph are drawn as '?'.
void draw_text(RgbImage& image, int x, int y, const std::string& text, Rgb8 color, int scale);

/// Fills the rectangle [x, x + w) x [y, y + h) (clipped), blending with `opacity` in [0, 1].
void fill_rect(RgbImage& image, int x, int y, int w, int h, Rgb8 color, double opacity = 1.0);

/// One legend entry: a colour swatch and its caption.
struct LegendEntry {
  Rgb8 color;
  std::string caption;
};

/// Draws a boxed legend (swatches and captions, one per line) with its top-left corner at
/// (x, y); returns its height in pixels (legend_height).
int draw_legend(RgbImage& image, int x, int y, const std::vector<LegendEntry>& entries, int scale);

/// Height in pixels of the legend draw_legend draws (0 without entries).
int legend_height(const std::vector<LegendEntry>& entries, int scale);

/// Height in pixels of the box draw_color_bar draws for a bar of `h` pixels (title and labels
/// included).
int color_bar_box_height(int h, int scale);

/// Draws a vertical colour bar of `h` pixels (value `hi` on top) with tick labels at both
/// ends and the middle, and a title above; `color_of(t)` gives the colour of t in [0, 1].
/// Returns the total width used.
int draw_color_bar(RgbImage& image, int x, int y, int h, double lo, double hi, const std::string& title,
                   Rgb8 (*color_of)(double), int scale);

}  // namespace polyskel::render
