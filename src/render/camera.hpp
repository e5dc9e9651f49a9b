// Cameras: where the eye is, what it looks at, and its vertical field of view. Named presets:
// `fig2` (the paper's Figure 2: 62 m of x in front of the barrier, seen obliquely from above)
// and the scene's [render.cameras.NAME] (position + target, or a span of x in front of the
// barrier).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"

namespace pancake::render {

struct Camera {
  std::array<double, 3> position{0, 0, 10};
  std::array<double, 3> target{0, 0, 0};
  double fov = 40.0;  // degrees, vertical
};

// projection * view (OpenGL clip space), column-major: row r, column c at m[c * 4 + r]
std::array<double, 16> view_projection(const Camera& camera, double aspect, double near = 0.1, double far = 5000.0);

// pixel coordinates (x to the right, y down from the top row) of a world point in a frame of
// width x height; nullopt when it is behind the camera
std::optional<std::array<double, 2>> project_to_pixel(const Camera& camera, int width, int height,
                                                      const std::array<double, 3>& point);

// x of the barrier, or the end of the domain when the scene has none
double barrier_x(const Scene& scene);

// a view that frames `span` metres of x ending at the barrier across the whole image width,
// looking down on the channel at about 40 degrees from the -y side
Camera span_camera(const Scene& scene, double span, double aspect, double fov = 30.0);

// the named preset: "fig2" unless the scene defines a camera of that name, then the scene's;
// an unknown name is a pancake::InputError listing the known ones
Camera select_camera(const Scene& scene, const std::string& name, double aspect);

// names select_camera accepts for this scene
std::vector<std::string> camera_names(const Scene& scene);

}  // namespace pancake::render
