// The overlays: the bitmap font, the scale bar's length, and that each overlay draws where it
// should.
#include "render/overlay.hpp"

#include <gtest/gtest.h>

#include "render/bitmap_font.hpp"
#include "scene/scene_file.hpp"

namespace pancake::render {
namespace {

Image blank(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(std::size_t(w) * std::size_t(h) * 4, 0);
  return img;
}

std::size_t lit(const Image& img, int x0, int y0, int x1, int y1) {
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (img.rgba[(std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 4] != 0) ++n;
  return n;
}

TEST(BitmapFont, DrawsEachGlyphInItsCellAndScales) {
  EXPECT_EQ(text_width("ab", 1), 11);
  EXPECT_EQ(text_width("ab", 3), 33);
  Image img = blank(40, 10);
  draw_text(img, 0, 0, "1", 1, {255, 255, 255});
  // '1': a flag, a stroke and a foot: 10 pixels, inside the 5x7 cell
  EXPECT_EQ(lit(img, 0, 0, 5, 7), 10u);
  EXPECT_EQ(lit(img, 0, 0, 40, 10), 10u);
  Image big = blank(40, 30);
  draw_text(big, 0, 0, "1", 3, {255, 255, 255});
  EXPECT_EQ(lit(big, 0, 0, 40, 30), 90u);
  // different characters differ; a space draws nothing; an unknown one draws a box
  Image a = blank(10, 8), b = blank(10, 8), sp = blank(10, 8), box = blank(10, 8);
  draw_text(a, 0, 0, "a", 1, {255, 255, 255});
  draw_text(b, 0, 0, "e", 1, {255, 255, 255});
  draw_text(sp, 0, 0, " ", 1, {255, 255, 255});
  draw_text(box, 0, 0, "~", 1, {255, 255, 255});
  EXPECT_NE(a.rgba, b.rgba);
  EXPECT_EQ(lit(sp, 0, 0, 10, 8), 0u);
  EXPECT_EQ(lit(box, 0, 0, 10, 8), 20u);
  // clipped at the edges without harm
  draw_text(a, 8, 5, "xyz", 2, {255, 255, 255});
}

TEST(Overlay, ScaleBarIsARoundLengthTrueAtTheTarget) {
  Camera c;  // looking straight down from 100 m with 40 degrees of vertical field
  c.position = {0, 0, 100};
  c.target = {0, 0, 0};
  c.fov = 40.0;
  const auto bar = scale_bar_for(c, 400, 300);
  ASSERT_TRUE(bar);
  // the frame is 2 * 100 tan(20 deg) * 4/3 = 97 m wide: a fifth is 19.4 m -> 10 m
  EXPECT_DOUBLE_EQ(bar->metres, 10.0);
  EXPECT_NEAR(bar->pixels, 10.0 / 97.05 * 400, 1.0);
}

TEST(Overlay, DrawsTimeScaleBarAndLegendInTheirCorners) {
  const Scene scene = parse_scene_text(
      "[run]\nduration = 1.0\n[floes]\nconcentration = 0.1\n[gravity]\n[water]\n[waves]\nheight = 3.5\n", "o.toml");
  Camera c;
  c.position = {50, -30, 30};
  c.target = {50, 4, 0};
  const ColorScale scale = color_scale(ColorBy::height, scene);
  const int w = 320, h = 180;
  auto corners = [&](const OverlayOptions& o) {
    Image img = blank(w, h);
    draw_overlay(img, scene, 12.5, c, scale, o);
    return std::array<std::size_t, 3>{lit(img, 0, 0, w / 3, h / 3), lit(img, 0, 2 * h / 3, w / 3, h),
                                      lit(img, 2 * w / 3, 0, w, h)};
  };
  const auto all = corners({});
  EXPECT_GT(all[0], 100u);  // time and H, top left
  EXPECT_GT(all[1], 100u);  // scale bar, bottom left
  EXPECT_GT(all[2], 400u);  // legend, right
  OverlayOptions none;
  none.time = none.scale_bar = none.legend = false;
  EXPECT_EQ(corners(none), (std::array<std::size_t, 3>{0, 0, 0}));
  EXPECT_EQ(format_value(0.5), "0.5");
  EXPECT_EQ(format_value(-1e-15), "0");
}

}  // namespace
}  // namespace pancake::render
