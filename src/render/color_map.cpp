#include "render/color_map.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/errors.hpp"

namespace pancake::render {

const char* to_string(ColorBy c) {
  switch (c) {
    case ColorBy::height: return "height";
    case ColorBy::speed: return "speed";
    case ColorBy::layer: return "layer";
  }
  return "?";
}

ColorBy parse_color_by(std::string_view name) {
  if (name == "height") return ColorBy::height;
  if (name == "speed") return ColorBy::speed;
  if (name == "layer") return ColorBy::layer;
  std::string msg = "colour variable '";
  msg += name;
  msg += "': expected height, speed or layer";
  throw InputError(msg);
}

ColorScale color_scale(ColorBy variable, const Scene& scene) {
  ColorScale s;
  s.variable = variable;
  switch (variable) {
    case ColorBy::height: {
      // floes ride the wave: its amplitude on both sides, and six thicknesses of pile above
      const double amplitude = scene.waves ? 0.5 * scene.waves->height : 0.0;
      s.min = -amplitude - 0.5 * scene.floes.thickness;
      s.max = amplitude + 6.0 * scene.floes.thickness;
      s.label = "height (m)";
      break;
    }
    case ColorBy::speed:
      s.min = 0.0;
      s.max = 2.0;
      s.label = "speed (m/s)";
      break;
    case ColorBy::layer:
      s.min = 1.0;
      s.max = 5.0;
      s.label = "layer";
      s.open_top = true;
      break;
  }
  return s;
}

Rgb viridis(double t) {
  t = std::clamp(t, 0.0, 1.0);
  static constexpr double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                                     {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                                     {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                                     {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                                     {6.228269936347081, 14.17993336680509, 56.69055260068105},
                                     {4.776384997670288, -13.74514537774601, -65.35303263337234},
                                     {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  Rgb out;
  for (int k = 0; k < 3; ++k) {
    double v = c[6][k];
    for (int i = 5; i >= 0; --i) v = c[i][k] + t * v;
    out[std::size_t(k)] = std::uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
  }
  return out;
}

std::vector<double> floe_layers(const std::vector<SnapshotFloe>& floes, double radius, double period_y) {
  // a grid of cells one radius wide: the floes under a centre lie in its 3x3 cells
  const double cell = std::max(radius, 1e-6);
  auto key = [](long i, long j) { return (std::uint64_t(std::uint32_t(i)) << 32) | std::uint32_t(j); };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  grid.reserve(floes.size());
  const bool periodic = period_y > 0;
  const long ny = periodic ? std::max(1L, long(std::floor(period_y / cell))) : 0;
  auto cell_j = [&](double y) {
    long j = long(std::floor(y / cell));
    if (periodic) j = ((j % ny) + ny) % ny;
    return j;
  };
  for (std::size_t i = 0; i < floes.size(); ++i)
    grid[key(long(std::floor(floes[i].position[0] / cell)), cell_j(floes[i].position[1]))].push_back(i);
  std::vector<double> layer(floes.size(), 1.0);
  for (std::size_t i = 0; i < floes.size(); ++i) {
    const auto& p = floes[i].position;
    const long ci = long(std::floor(p[0] / cell)), cj = cell_j(p[1]);
    int under = 0;
    // the 3x3 cells around the centre; with fewer than 3 cells across the period, each once
    long js[3] = {cj - 1, cj, cj + 1};
    int nj = 3;
    if (periodic && ny < 3) {
      nj = int(ny);
      for (int k = 0; k < nj; ++k) js[k] = k;
    } else if (periodic) {
      for (long& j : js) j = ((j % ny) + ny) % ny;
    }
    for (long di = -1; di <= 1; ++di)
      for (int jn = 0; jn < nj; ++jn) {
        const long j = js[jn];
        const auto it = grid.find(key(ci + di, j));
        if (it == grid.end()) continue;
        for (std::size_t k : it->second) {
          if (k == i) continue;
          const auto& q = floes[k].position;
          if (!(q[2] < p[2])) continue;
          double dy = q[1] - p[1];
          if (periodic) dy -= period_y * std::round(dy / period_y);
          const double dx = q[0] - p[0];
          if (dx * dx + dy * dy < radius * radius) ++under;
        }
      }
    layer[i] = 1.0 + under;
  }
  return layer;
}

std::vector<FloePose> floe_poses(const std::vector<SnapshotFloe>& floes, ColorBy variable, const Scene& scene) {
  std::vector<double> layers;
  if (variable == ColorBy::layer) layers = floe_layers(floes, 0.5 * scene.floes.diameter, scene.domain.width);
  std::vector<FloePose> out;
  out.reserve(floes.size());
  for (std::size_t i = 0; i < floes.size(); ++i) {
    const auto& f = floes[i];
    FloePose p{f.position[0],    f.position[1],    f.position[2],   f.orientation[0],
               f.orientation[1], f.orientation[2], f.orientation[3]};
    switch (variable) {
      case ColorBy::height: p.value = f.position[2]; break;
      case ColorBy::speed:
        p.value = std::sqrt(f.velocity[0] * f.velocity[0] + f.velocity[1] * f.velocity[1] +
                            f.velocity[2] * f.velocity[2]);
        break;
      case ColorBy::layer: p.value = layers[i]; break;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace pancake::render
