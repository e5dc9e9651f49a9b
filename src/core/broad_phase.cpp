#include "core/broad_phase.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/parallel.hpp"
#include "core/state.hpp"

namespace pancake {

BroadPhase::BroadPhase(double reach, double width) : reach_(reach), width_(width) {
  if (!(reach > 0.0) || !(width >= 2.0 * reach))
    throw std::invalid_argument("broad phase: the domain width must be at least two floe diameters");
  ny_ = std::max(1, static_cast<int>(std::floor(width / reach)));
  cell_y_ = width / ny_;
}

void BroadPhase::find_pairs(const std::vector<Vec3>& positions, std::vector<CandidatePair>& pairs,
                            bool match_previous) {
  const std::size_t n = positions.size();
  if (n < 2) {
    pairs.clear();
    return;
  }

  // columns in x cover the floes present, at least `reach` wide (wider when floes are spread
  // far apart, so that the grid never holds more than a few cells per floe). A floe whose
  // position is not finite gets no pairs: the run's health check reports it after the step.
  double xmin = INFINITY, xmax = -INFINITY, zmin = INFINITY, zmax = -INFINITY;
  for (const Vec3& p : positions) {
    if (!p.allFinite()) continue;
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  if (!(xmin <= xmax)) {
    pairs.clear();
    return;
  }
  const double max_columns = 4.0 * static_cast<double>(n) + 16.0;
  cell_x_ = std::max(reach_, (xmax - xmin) / max_columns);
  const int nx = std::max(1, static_cast<int>(std::min(max_columns, (xmax - xmin) / cell_x_)) + 1);
  // Layers in z where the floes stand deep, so that a floe meets only the floes at its own
  // height: a pile's keel reaches metres below its sail (10 m in the shortened H = 5 m
  // scene's pile, where the columns alone tested twelve times as many pairs as they listed).
  // The layers are at least `reach` thick and add no more cells than two a floe beyond the
  // columns', so a loose layer keeps one (its columns already hold about one floe each)
  const double columns = static_cast<double>(nx) * ny_;
  const double max_layers = std::max(1.0, std::floor((2.0 * static_cast<double>(n) + 16.0) / columns));
  cell_z_ = std::max(reach_, (zmax - zmin) / max_layers);
  nz_ = std::max(1, static_cast<int>(std::min(max_layers, (zmax - zmin) / cell_z_)) + 1);
  if (nz_ == 2) nz_ = 1;  // (every floe would meet both)
  const std::size_t ncells = static_cast<std::size_t>(nx) * ny_ * nz_;

  // counting sort of slots into cells (the last one, past the grid, holds the non-finite);
  // within a cell, slots stay in increasing order. A column's layers are consecutive cells,
  // and so are a column's rows where there is one layer
  cell_start_.assign(ncells + 2, 0);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!positions[i].allFinite()) {
      cell_of_[i] = static_cast<std::uint32_t>(ncells);
    } else {
      const int cx = std::min(nx - 1, static_cast<int>((positions[i].x() - xmin) / cell_x_));
      const int cy = std::min(ny_ - 1, static_cast<int>(wrap_periodic(positions[i].y(), width_) / cell_y_));
      const int cz = nz_ == 1 ? 0 : std::min(nz_ - 1, static_cast<int>((positions[i].z() - zmin) / cell_z_));
      cell_of_[i] = static_cast<std::uint32_t>((cx * ny_ + cy) * nz_ + cz);
    }
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c <= ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  ncells_ = ncells;

  // each floe's pairs (with later slots) on their own; blocks of consecutive slots go to the
  // threads and are joined in slot order, so the list is the same for any thread count
  const int threads = n >= parallel_min_floes ? max_threads() : 1;
  if (static_cast<int>(per_thread_.size()) < threads) per_thread_.resize(threads);
  for (auto& out : per_thread_) out.value.clear();  // OpenMP may start fewer threads than asked
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const int t = thread_index();
    const int nt = thread_count();
    pairs_of(positions, n * t / nt, n * (t + 1) / nt, nx, per_thread_[t].value);
    if (match_previous) match(pairs, per_thread_[t].value);
  }
  pairs.clear();
  for (int t = 0; t < threads; ++t) pairs.insert(pairs.end(), per_thread_[t].value.begin(), per_thread_[t].value.end());
}

void BroadPhase::match(const std::vector<CandidatePair>& previous, std::vector<CandidatePair>& found) {
  // both sorted by (a, b): a walk through previous from the first pair of found's first floe
  if (found.empty()) return;
  auto by_a = [](const CandidatePair& c, std::uint32_t a) { return c.a < a; };
  std::size_t k = static_cast<std::size_t>(std::lower_bound(previous.begin(), previous.end(), found.front().a, by_a) -
                                           previous.begin());
  const std::size_t end = previous.size();
  for (CandidatePair& p : found) {
    while (k < end && (previous[k].a < p.a || (previous[k].a == p.a && previous[k].b < p.b))) ++k;
    const bool same = k < end && previous[k].a == p.a && previous[k].b == p.b && previous[k].shift_y == p.shift_y;
    p.listed = same ? static_cast<std::uint32_t>(k) : not_listed;
  }
}

void BroadPhase::pairs_of(const std::vector<Vec3>& positions, std::size_t first, std::size_t last,
                          int nx, std::vector<CandidatePair>& out) const {
  const double reach2 = reach_ * reach_;
  for (std::size_t i = first; i < last; ++i) {
    if (cell_of_[i] >= ncells_) continue;
    // (one layer, most grids: no division by the layers)
    const std::uint32_t layers = static_cast<std::uint32_t>(nz_);
    const std::uint32_t column = layers == 1 ? cell_of_[i] : cell_of_[i] / layers;
    const int cz = layers == 1 ? 0 : static_cast<int>(cell_of_[i] - column * layers);
    const int cx = static_cast<int>(column / ny_);
    const int cy = static_cast<int>(column - static_cast<std::uint32_t>(cx) * ny_);
    // the neighbouring cells of a column as runs of consecutive cells: with one layer, one run
    // of three rows in y away from the seam, else each row on its own, each once even when
    // the grid has fewer than three rows; with layers, each row's run of up to three layers.
    // The pairs are sorted below, so the order they are found in does not matter
    int run_first[3], run_count[3];
    int runs = 0;
    if (nz_ == 1 && cy >= 1 && cy + 1 < ny_) {
      run_first[0] = cy - 1;
      run_count[0] = 3;
      runs = 1;
    } else {
      const int z_first = std::max(0, cz - 1);
      const int z_count = std::min(nz_ - 1, cz + 1) - z_first + 1;
      int rows[3];
      int nrows = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        const int r = ((cy + dy) % ny_ + ny_) % ny_;
        if (std::find(rows, rows + nrows, r) == rows + nrows) rows[nrows++] = r;
      }
      for (int k = 0; k < nrows; ++k) {
        run_first[k] = rows[k] * nz_ + z_first;
        run_count[k] = z_count;
      }
      runs = nrows;
    }
    const Vec3 xi = positions[i];
    const std::size_t begin = out.size();
    const std::size_t column_cells = static_cast<std::size_t>(ny_) * layers;
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = cx + dx;
      if (x < 0 || x >= nx) continue;
      for (int k = 0; k < runs; ++k) {
        const std::size_t c = static_cast<std::size_t>(x) * column_cells + run_first[k];
        const std::uint32_t end = cell_start_[c + run_count[k]];
        for (std::uint32_t s = cell_start_[c]; s < end; ++s) {
          const std::uint32_t j = cell_items_[s];
          if (j <= i) continue;
          const Vec3 d = positions[j] - xi;
          // nearest periodic image in y
          const double shift = image_shift(d.y(), width_);
          const double dy = d.y() + shift;
          if (d.x() * d.x() + dy * dy + d.z() * d.z() < reach2)
            out.push_back({static_cast<std::uint32_t>(i), j, shift});
        }
      }
    }
    // by b: an insertion sort, as the pairs come in runs of ascending slots (each cell's), a
    // few a floe (std::sort's set-up cost a fifth of a pile's rebuild)
    CandidatePair* found = out.data() + begin;
    const std::size_t count = out.size() - begin;
    for (std::size_t m = 1; m < count; ++m) {
      if (!(found[m].b < found[m - 1].b)) continue;
      const CandidatePair moving = found[m];
      std::size_t at = m;
      do {
        found[at] = found[at - 1];
        --at;
      } while (at > 0 && moving.b < found[at - 1].b);
      found[at] = moving;
    }
  }
}

}  // namespace pancake
