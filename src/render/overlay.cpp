#include "render/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace pancake::render {

namespace {
constexpr Rgb ink{20, 20, 20};
constexpr Rgb paper{255, 255, 255};
constexpr double panel_alpha = 0.7;

// a box of text lines on a light panel, top-left corner at (x, y)
void text_panel(Image& frame, int x, int y, const std::vector<std::string>& lines, int scale) {
  int w = 0;
  for (const auto& l : lines) w = std::max(w, text_width(l, scale));
  const int pad = 2 * scale, line_h = text_height(scale) + 2 * scale;
  fill_rect(frame, x, y, w + 2 * pad, int(lines.size()) * line_h + pad, paper, panel_alpha);
  for (std::size_t i = 0; i < lines.size(); ++i)
    draw_text(frame, x + pad, y + pad + int(i) * line_h, lines[i], scale, ink);
}
}  // namespace

int default_text_scale(int height) { return std::max(1, (height + 100) / 300); }

std::string format_value(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", std::abs(v) < 1e-12 ? 0.0 : v);
  return text;
}

std::optional<ScaleBar> scale_bar_for(const Camera& camera, int width, int height) {
  // pixels per metre along x at the target
  const auto a = project_to_pixel(camera, width, height, {camera.target[0] - 0.5, camera.target[1], camera.target[2]});
  const auto b = project_to_pixel(camera, width, height, {camera.target[0] + 0.5, camera.target[1], camera.target[2]});
  if (!a || !b) return std::nullopt;
  const double px_per_m = std::hypot((*b)[0] - (*a)[0], (*b)[1] - (*a)[1]);
  if (!(px_per_m > 0.0)) return std::nullopt;
  const double want = 0.2 * width / px_per_m;
  const double decade = std::pow(10.0, std::floor(std::log10(want)));
  double metres = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade <= want) metres = m * decade;
  return ScaleBar{metres, std::max(1, int(std::lround(metres * px_per_m)))};
}

void draw_overlay(Image& frame, const Scene& scene, double t, const Camera& camera, const ColorScale& scale,
                  const OverlayOptions& options) {
  const int s = options.text_scale > 0 ? options.text_scale : default_text_scale(frame.height);
  const int margin = 4 * s;
  if (options.time) {
    std::vector<std::string> lines;
    char text[64];
    std::snprintf(text, sizeof text, "t = %.1f s", t);
    lines.emplace_back(text);
    if (scene.waves) {
      std::snprintf(text, sizeof text, "H = %.3g m", scene.waves->height);
      lines.emplace_back(text);
    }
    text_panel(frame, margin, margin, lines, s);
  }
  if (options.scale_bar) {
    if (const auto bar = scale_bar_for(camera, frame.width, frame.height)) {
      const std::string label = format_value(bar->metres) + " m";
      const int bar_h = 2 * s, tick = 3 * s;
      const int w = std::max(bar->pixels, text_width(label, s)) + 4 * s;
      const int h = text_height(s) + bar_h + tick + 6 * s;
      const int x = margin, y = frame.height - margin - h;
      fill_rect(frame, x, y, w, h, paper, panel_alpha);
      draw_text(frame, x + 2 * s, y + 2 * s, label, s, ink);
      const int by = y + h - 2 * s - bar_h;
      fill_rect(frame, x + 2 * s, by, bar->pixels, bar_h, ink);
      fill_rect(frame, x + 2 * s, by - tick, s, tick, ink);
      fill_rect(frame, x + 2 * s + bar->pixels - s, by - tick, s, tick, ink);
    }
  }
  if (options.legend) {
    // a vertical gradient, max at the top, with three tick labels
    const int bar_w = 4 * s;
    const int bar_h = std::max(20, frame.height / 3);
    const std::string top = format_value(scale.max) + (scale.open_top ? "+" : "");
    const std::string mid = format_value(0.5 * (scale.min + scale.max));
    const std::string bottom = format_value(scale.min);
    const int labels_w = std::max({text_width(top, s), text_width(mid, s), text_width(bottom, s)});
    const int w = std::max(bar_w + 2 * s + labels_w, text_width(scale.label, s)) + 4 * s;
    const int h = text_height(s) + 4 * s + bar_h + text_height(s) + 2 * s;
    const int x = frame.width - margin - w, y = margin;
    fill_rect(frame, x, y, w, h, paper, panel_alpha);
    draw_text(frame, x + 2 * s, y + 2 * s, scale.label, s, ink);
    const int bx = x + 2 * s, by = y + text_height(s) + 4 * s + text_height(s) / 2;
    for (int r = 0; r < bar_h; ++r)
      fill_rect(frame, bx, by + r, bar_w, 1, viridis(1.0 - (r + 0.5) / bar_h));
    const int lx = bx + bar_w + 2 * s, th = text_height(s);
    draw_text(frame, lx, by - th / 2, top, s, ink);
    draw_text(frame, lx, by + bar_h / 2 - th / 2, mid, s, ink);
    draw_text(frame, lx, by + bar_h - th / 2, bottom, s, ink);
  }
}

}  // namespace pancake::render
