// A small built-in 5x7 bitmap font (printable ASCII; our own glyph table) for the overlays and
// figure labels, drawn straight into an RGBA8 image, scaled by whole pixels. Deterministic on
// every machine: no system fonts, so golden images do not depend on what is installed.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "render/renderer.hpp"

namespace pancake::render {

using Rgb = std::array<std::uint8_t, 3>;

constexpr int glyph_width = 5;   // pixels, before scaling
constexpr int glyph_height = 7;
constexpr int glyph_advance = 6; // one column of spacing

// width and height in pixels of a line of text at this scale
int text_width(std::string_view text, int scale);
inline int text_height(int scale) { return glyph_height * scale; }

// draws text with its top-left corner at (x, y); pixels outside the image are skipped.
// A character without a glyph is drawn as a hollow box.
void draw_text(Image& image, int x, int y, std::string_view text, int scale, Rgb color);

// a filled rectangle, alpha 0..1 blended over the image, clipped
void fill_rect(Image& image, int x, int y, int w, int h, Rgb color, double alpha = 1.0);

}  // namespace pancake::render
