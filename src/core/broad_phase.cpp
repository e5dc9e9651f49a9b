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

void BroadPhase::find_pairs(const std::vector<Vec3>& positions, std::vector<CandidatePair>& pairs) {
  pairs.clear();
  const std::size_t n = positions.size();
  if (n < 2) return;

  // columns in x cover the floes present, at least `reach` wide (wider when floes are spread
  // far apart, so that the grid never holds more than a few cells per floe). A floe whose
  // position is not finite gets no pairs: the run's health check reports it after the step.
  double xmin = INFINITY, xmax = -INFINITY;
  for (const Vec3& p : positions) {
    if (!p.allFinite()) continue;
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  if (!(xmin <= xmax)) return;
  const double max_columns = 4.0 * static_cast<double>(n) + 16.0;
  cell_x_ = std::max(reach_, (xmax - xmin) / max_columns);
  const int nx = std::max(1, static_cast<int>(std::min(max_columns, (xmax - xmin) / cell_x_)) + 1);
  const std::size_t ncells = static_cast<std::size_t>(nx) * ny_;

  // counting sort of slots into cells (the last one, past the grid, holds the non-finite);
  // within a cell, slots stay in increasing order
  cell_start_.assign(ncells + 2, 0);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!positions[i].allFinite()) {
      cell_of_[i] = static_cast<std::uint32_t>(ncells);
    } else {
      const int cx = std::min(nx - 1, static_cast<int>((positions[i].x() - xmin) / cell_x_));
      const int cy = std::min(ny_ - 1, static_cast<int>(wrap_periodic(positions[i].y(), width_) / cell_y_));
      cell_of_[i] = static_cast<std::uint32_t>(cx * ny_ + cy);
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
  }
  for (int t = 0; t < threads; ++t) pairs.insert(pairs.end(), per_thread_[t].value.begin(), per_thread_[t].value.end());
}

void BroadPhase::pairs_of(const std::vector<Vec3>& positions, std::size_t first, std::size_t last,
                          int nx, std::vector<CandidatePair>& out) const {
  const double reach2 = reach_ * reach_;
  for (std::size_t i = first; i < last; ++i) {
    if (cell_of_[i] >= ncells_) continue;
    const int cx = static_cast<int>(cell_of_[i] / ny_);
    const int cy = static_cast<int>(cell_of_[i] % ny_);
    // the neighbouring rows in y as runs of consecutive cells of a column (a column's cells
    // are consecutive, and so are their slots in cell_items_): one run of three rows away
    // from the seam, else each row on its own, each once even when the grid has fewer than
    // three rows. The pairs are sorted below, so the order they are found in does not matter
    int run_first[3], run_count[3];
    int runs = 0;
    if (cy >= 1 && cy + 1 < ny_) {
      run_first[0] = cy - 1;
      run_count[0] = 3;
      runs = 1;
    } else {
      int rows[3];
      int nrows = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        const int r = ((cy + dy) % ny_ + ny_) % ny_;
        if (std::find(rows, rows + nrows, r) == rows + nrows) rows[nrows++] = r;
      }
      for (int k = 0; k < nrows; ++k) {
        run_first[k] = rows[k];
        run_count[k] = 1;
      }
      runs = nrows;
    }
    const Vec3 xi = positions[i];
    const std::size_t begin = out.size();
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = cx + dx;
      if (x < 0 || x >= nx) continue;
      for (int k = 0; k < runs; ++k) {
        const std::size_t c = static_cast<std::size_t>(x) * ny_ + run_first[k];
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
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(begin), out.end(),
              [](const CandidatePair& p, const CandidatePair& q) { return p.b < q.b; });
  }
}

}  // namespace pancake
