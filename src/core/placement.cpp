#include "core/placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/broad_phase.hpp"
#include "core/effects/buoyancy.hpp"
#include "core/effects/waves.hpp"
#include "core/errors.hpp"

namespace pancake {

double equilibrium_height(const FloeShape& shape, double water_density) {
  // V_sub falls from the whole volume (h = -r2) to 0 (h = r2): bisect on V_sub = m / rho_w
  const ExactBuoyancy exact(shape);
  const double target = shape.mass / water_density;
  double lo = -shape.r2, hi = shape.r2;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (exact.below_plane(mid, 0.0).volume > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<Vec3> random_layer(const Scene& scene, const FloeShape& shape,
                               const std::vector<Vec3>& existing) {
  const double length = scene.barrier ? scene.barrier->position : scene.domain.length;
  const double width = scene.domain.width;
  const double r = shape.outer_radius();
  const double target = *scene.floes.concentration;
  const double disk_area = std::numbers::pi * r * r;
  const std::size_t wanted =
      static_cast<std::size_t>(std::llround(target * length * width / disk_area));

  // random sequential addition on a grid of cells one diameter wide
  const double cell = 2.0 * r;
  const int nx = std::max(1, static_cast<int>(std::floor(length / cell)));
  const int ny = std::max(1, static_cast<int>(std::floor(width / cell)));
  const double cx = length / nx, cy = width / ny;
  std::vector<std::vector<Vec3>> grid(static_cast<std::size_t>(nx) * ny);
  auto cell_of = [&](const Vec3& p) {
    const int i = std::clamp(static_cast<int>(p.x() / cx), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(wrap_periodic(p.y(), width) / cy), 0, ny - 1);
    return std::pair{i, j};
  };
  for (const Vec3& p : existing) {
    auto [i, j] = cell_of(p);
    grid[static_cast<std::size_t>(i) * ny + j].push_back(p);
  }

  // floating at rest: the centre at its equilibrium height under the surface at t = 0
  Wave wave;
  if (scene.waves) {
    wave.height = scene.waves->height;
    wave.length = scene.waves->length;
    wave.g = scene.gravity ? scene.gravity->g : 9.81;
  }
  const double h_eq = scene.water ? equilibrium_height(shape, scene.water->density) : 0.0;
  SeededRandom rng(scene.run.seed);
  std::vector<Vec3> out;
  out.reserve(wanted);
  const std::size_t max_attempts = 2000 * wanted + 100000;
  for (std::size_t attempt = 0; out.size() < wanted && attempt < max_attempts; ++attempt) {
    const double x = r + rng.uniform() * (length - 2.0 * r);
    const Vec3 p(x, rng.uniform() * width, scene.water ? wave.elevation(x, 0.0) + h_eq : 0.0);
    auto [i, j] = cell_of(p);
    bool free = true;
    for (int di = -1; di <= 1 && free; ++di) {
      const int ii = i + di;
      if (ii < 0 || ii >= nx) continue;
      for (int dj = -1; dj <= 1 && free; ++dj) {
        const int jj = ((j + dj) % ny + ny) % ny;
        for (const Vec3& q : grid[static_cast<std::size_t>(ii) * ny + jj]) {
          double dy = q.y() - p.y();
          dy -= width * std::round(dy / width);
          const double dx = q.x() - p.x();
          if (dx * dx + dy * dy < 4.0 * r * r) {
            free = false;
            break;
          }
        }
      }
    }
    if (!free) continue;
    grid[static_cast<std::size_t>(i) * ny + j].push_back(p);
    out.push_back(p);
  }
  if (out.size() < wanted) {
    std::ostringstream msg;
    msg << "floes.concentration: placed " << out.size() << " of " << wanted
        << " floes before the layer jammed; use a lower concentration";
    throw InputError(msg.str());
  }
  // in order along the domain: the floes' slots (and ids) then follow space, so that the
  // per-pair loops, which run in slot order, find a floe's neighbours near it in memory;
  // inflow appends its floes at the other end in time order, which keeps that order roughly
  std::sort(out.begin(), out.end(), [](const Vec3& a, const Vec3& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  return out;
}

}  // namespace pancake
