#include "render/camera.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace pancake::render {

double barrier_x(const Scene& scene) {
  if (scene.barrier && scene.barrier->position > 0.0) return scene.barrier->position;
  return scene.domain.length;
}

Camera span_camera(const Scene& scene, double span, double aspect, double fov) {
  constexpr double deg = std::numbers::pi / 180.0;
  const double xb = barrier_x(scene);
  const double half_h = std::tan(0.5 * fov * deg);  // tan of half the vertical field
  const double half_w = half_h * aspect;             // tan of half the horizontal field
  // distance at which the span fills the width at the target, with a 3 % margin
  const double distance = 0.5 * span * 1.03 / half_w;
  const double elevation = 40.0 * deg;
  Camera c;
  c.fov = fov;
  c.target = {xb - 0.5 * span, 0.5 * scene.domain.width, 0.0};
  c.position = {c.target[0], c.target[1] - distance * std::cos(elevation), distance * std::sin(elevation)};
  return c;
}

std::vector<std::string> camera_names(const Scene& scene) {
  std::vector<std::string> names{"fig2"};
  if (scene.render)
    for (const auto& [name, cfg] : scene.render->cameras)
      if (name != "fig2") names.push_back(name);
  return names;
}

Camera select_camera(const Scene& scene, const std::string& name, double aspect) {
  if (scene.render) {
    const auto it = scene.render->cameras.find(name);
    if (it != scene.render->cameras.end()) {
      const CameraConfig& cfg = it->second;
      if (cfg.position) {
        Camera c;
        c.fov = cfg.fov;
        c.position = *cfg.position;
        if (cfg.target) {
          c.target = *cfg.target;
        } else {
          c.target = {barrier_x(scene) - 31.0, 0.5 * scene.domain.width, 0.0};
        }
        return c;
      }
      Camera c = span_camera(scene, cfg.span.value_or(62.0), aspect, cfg.fov);
      if (cfg.target) {  // keep the framing distance, aim at the given point
        const std::array<double, 3> shift{(*cfg.target)[0] - c.target[0], (*cfg.target)[1] - c.target[1],
                                          (*cfg.target)[2] - c.target[2]};
        for (int i = 0; i < 3; ++i) {
          c.target[i] += shift[i];
          c.position[i] += shift[i];
        }
      }
      return c;
    }
  }
  if (name == "fig2") return span_camera(scene, 62.0, aspect);
  std::string known;
  for (const auto& n : camera_names(scene)) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown camera '" + name + "': this scene has " + known);
}

}  // namespace pancake::render
