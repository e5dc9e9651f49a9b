// What the floes are coloured by, and the colour map (viridis, the same polynomial as
// shaders/floe.frag) with its range and legend label.
//
// Variables:
//   height: height of the floe's centre above the still water level z = 0 (m)
//   speed:  |v| of the floe's centre (m/s), from the snapshot's velocities
//   layer:  1 + the number of other floes whose centre lies lower and within one floe radius
//           (d/2) of this floe's centre horizontally (across the periodic seam in y): 1 for a
//           floe on open water, 2 for one rafted on another, and so on
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/scene.hpp"
#include "io/snapshot_reader.hpp"
#include "render/bitmap_font.hpp"
#include "render/renderer.hpp"

namespace pancake::render {

enum class ColorBy { height, speed, layer };

const char* to_string(ColorBy c);
// "height" | "speed" | "layer"; anything else is a pancake::InputError naming the choices
ColorBy parse_color_by(std::string_view name);

struct ColorScale {
  ColorBy variable = ColorBy::height;
  double min = 0.0, max = 1.0;  // values at the two ends of the map
  std::string label;            // legend title with its unit
  bool open_top = false;        // values above max exist and are shown as max ("5+")
};

// the scale used for a scene: height from half a thickness under the wave trough to six
// thicknesses over its crest (the still water when there are no waves),
// speed 0..2 m/s (a little above the orbital speed of the paper's waves), layer 1..5+
ColorScale color_scale(ColorBy variable, const Scene& scene);

// viridis at t in [0, 1] (clamped), 8-bit sRGB
Rgb viridis(double t);

// the poses to draw, with `value` set to the chosen variable of each floe
std::vector<FloePose> floe_poses(const std::vector<SnapshotFloe>& floes, ColorBy variable, const Scene& scene);

// the layer number of each floe (see above); `radius` is d/2, `period_y` the domain width
std::vector<double> floe_layers(const std::vector<SnapshotFloe>& floes, double radius, double period_y);

}  // namespace pancake::render
