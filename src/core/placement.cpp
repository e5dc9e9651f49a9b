#include "core/placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>
#include <utility>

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

namespace {

// the random layer's grid of cells: the (x, y) of up to four centres per cell in place, one
// cache line, with the counts apart; the rest of a crowded cell in an overflow map
class PlacementGrid {
 public:
  explicit PlacementGrid(std::size_t cells) : cells_(cells), count_(cells, 0) {}
  void add(std::size_t c, double x, double y) {
    const int n = count_[c];
    if (n < in_place) {
      cells_[c].x[n] = x;
      cells_[c].y[n] = y;
    } else {
      overflow_[c].push_back({x, y});
    }
    if (n < 255) ++count_[c];
  }
  // whether f(x, y) holds for a centre in cell c
  template <class F>
  bool any_of(std::size_t c, F&& f) const {
    const int n = count_[c];
    const Cell& cell = cells_[c];
    for (int k = 0; k < std::min(n, in_place); ++k)
      if (f(cell.x[k], cell.y[k])) return true;
    if (n > in_place)
      for (const auto& [x, y] : overflow_.at(c))
        if (f(x, y)) return true;
    return false;
  }

 private:
  static constexpr int in_place = 4;
  struct alignas(64) Cell {
    double x[in_place];
    double y[in_place];
  };
  std::vector<Cell> cells_;
  std::vector<std::uint8_t> count_;
  std::unordered_map<std::size_t, std::vector<std::pair<double, double>>> overflow_;
};

}  // namespace

std::vector<Vec3> random_layer(const Scene& scene, const FloeShape& shape,
                               const std::vector<Vec3>& existing) {
  const double length = scene.barrier ? scene.barrier->position : scene.domain.length;
  const double width = scene.domain.width;
  const double r = shape.outer_radius();
  const double target = *scene.floes.concentration;
  const double disk_area = std::numbers::pi * r * r;
  const std::size_t wanted =
      static_cast<std::size_t>(std::llround(target * length * width / disk_area));

  // random sequential addition on a grid of cells one diameter wide (or a little more, to
  // fit the domain). The grid is flat: a cell keeps the (x, y) of its first four centres in
  // place, and the rest (floes given in `existing`, which may be stacked, or a fifth in a
  // stretched cell) in an overflow map. A try then reads its 9 cells from 3 runs of memory
  // instead of following 9 pointers, which at 10^6 floes no longer fit in cache.
  const double cell = 2.0 * r;
  const int nx = std::max(1, static_cast<int>(std::floor(length / cell)));
  const int ny = std::max(1, static_cast<int>(std::floor(width / cell)));
  const double cx = length / nx, cy = width / ny;
  PlacementGrid grid(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  auto cell_of = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>(x / cx), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(wrap_periodic(y, width) / cy), 0, ny - 1);
    return std::pair{i, j};
  };
  for (const Vec3& p : existing) {
    auto [i, j] = cell_of(p.x(), p.y());
    grid.add(static_cast<std::size_t>(i) * ny + j, p.x(), p.y());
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
  const double diameter2 = 4.0 * r * r;
  const std::size_t max_attempts = 2000 * wanted + 100000;
  for (std::size_t attempt = 0; out.size() < wanted && attempt < max_attempts; ++attempt) {
    const double x = r + rng.uniform() * (length - 2.0 * r);
    const double y = rng.uniform() * width;
    auto [i, j] = cell_of(x, y);
    // overlap with a centre (qx, qy), across the periodic seam (image_turns: std::round's
    // bits, without its call away from the seam)
    auto overlaps = [&](double qx, double qy) {
      const double dy = qy - y - width * image_turns((qy - y) / width);
      const double dx = qx - x;
      return dx * dx + dy * dy < diameter2;
    };
    bool free = true;
    for (int di = -1; di <= 1 && free; ++di) {
      const int ii = i + di;
      if (ii < 0 || ii >= nx) continue;
      for (int dj = -1; dj <= 1 && free; ++dj) {
        const int jj = ((j + dj) % ny + ny) % ny;
        free = !grid.any_of(static_cast<std::size_t>(ii) * ny + jj, overlaps);
      }
    }
    if (!free) continue;
    grid.add(static_cast<std::size_t>(i) * ny + j, x, y);
    // the height only for the floes kept: most tries near 50% are turned away
    out.emplace_back(x, y, scene.water ? wave.elevation(x, 0.0) + h_eq : 0.0);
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
