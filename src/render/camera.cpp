#include "render/camera.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace pancake::render {

namespace {
using V3 = std::array<double, 3>;
V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 normalized(V3 a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? V3{a[0] / n, a[1] / n, a[2] / n} : V3{0, 0, 1};
}
}  // namespace

std::array<double, 16> view_projection(const Camera& cam, double aspect, double near, double far) {
  const V3 f = normalized(sub(cam.target, cam.position));
  V3 up{0, 0, 1};
  if (std::abs(dot(f, up)) > 0.999) up = {0, 1, 0};
  const V3 s = normalized(cross(f, up));
  const V3 u = cross(s, f);
  std::array<double, 16> view{};
  view[0] = s[0]; view[4] = s[1]; view[8] = s[2]; view[12] = -dot(s, cam.position);
  view[1] = u[0]; view[5] = u[1]; view[9] = u[2]; view[13] = -dot(u, cam.position);
  view[2] = -f[0]; view[6] = -f[1]; view[10] = -f[2]; view[14] = dot(f, cam.position);
  view[15] = 1;
  const double t = 1.0 / std::tan(0.5 * cam.fov * std::numbers::pi / 180.0);
  std::array<double, 16> proj{};
  proj[0] = t / aspect;
  proj[5] = t;
  proj[10] = (far + near) / (near - far);
  proj[11] = -1;
  proj[14] = 2 * far * near / (near - far);
  std::array<double, 16> m{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      double v = 0;
      for (int k = 0; k < 4; ++k) v += proj[k * 4 + r] * view[c * 4 + k];
      m[c * 4 + r] = v;
    }
  return m;
}

std::optional<std::array<double, 2>> project_to_pixel(const Camera& cam, int width, int height,
                                                      const std::array<double, 3>& p) {
  const auto m = view_projection(cam, double(width) / double(height));
  double clip[4];
  for (int r = 0; r < 4; ++r) clip[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
  if (!(clip[3] > 0.0)) return std::nullopt;
  const double nx = clip[0] / clip[3], ny = clip[1] / clip[3];
  return std::array<double, 2>{0.5 * (nx + 1.0) * width, 0.5 * (1.0 - ny) * height};
}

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
