// Overlays drawn onto a rendered frame on the CPU with the built-in bitmap font: simulated
// time and wave height (top left), a scale bar (bottom left, true at the camera's target) and
// the colour map's legend (right).
#pragma once

#include <optional>
#include <string>

#include "core/scene.hpp"
#include "render/camera.hpp"
#include "render/color_map.hpp"
#include "render/renderer.hpp"

namespace pancake::render {

struct OverlayOptions {
  bool time = true;        // "t = 12.0 s" and, with waves, "H = 3.5 m"
  bool scale_bar = true;
  bool legend = true;
  int text_scale = 0;      // pixels per font pixel; 0: from the frame height
};

// text scale for a frame: 1 up to 499 rows, 2 up to 799, 3 up to 1099, ...
int default_text_scale(int height);

// a round length (1, 2 or 5 times a power of ten, in m) close to a fifth of the frame's width
// at the camera's target, and its length in pixels; nullopt when the target is not in view
struct ScaleBar {
  double metres = 0.0;
  int pixels = 0;
};
std::optional<ScaleBar> scale_bar_for(const Camera& camera, int width, int height);

// "1.5", "20", "0.083": a tick label
std::string format_value(double v);

void draw_overlay(Image& frame, const Scene& scene, double t, const Camera& camera, const ColorScale& scale,
                  const OverlayOptions& options = {});

}  // namespace pancake::render
