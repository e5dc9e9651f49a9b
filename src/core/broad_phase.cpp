#include "core/broad_phase.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

  // columns in x cover the floes present; cells are at least `reach` wide in both directions
  double xmin = positions[0].x(), xmax = xmin;
  for (const Vec3& p : positions) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  const int nx = std::max(1, static_cast<int>((xmax - xmin) / reach_) + 1);
  const std::size_t ncells = static_cast<std::size_t>(nx) * ny_;

  // counting sort of slots into cells; within a cell, slots stay in increasing order
  cell_start_.assign(ncells + 1, 0);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(nx - 1, static_cast<int>((positions[i].x() - xmin) / reach_));
    const int cy = std::min(ny_ - 1, static_cast<int>(wrap_periodic(positions[i].y(), width_) / cell_y_));
    cell_of_[i] = static_cast<std::uint32_t>(cx * ny_ + cy);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);

  const double reach2 = reach_ * reach_;
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = static_cast<int>(cell_of_[i] / ny_);
    const int cy = static_cast<int>(cell_of_[i] % ny_);
    // neighbouring rows in y, each once even when the grid has fewer than three rows
    int rows[3];
    int nrows = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      const int r = ((cy + dy) % ny_ + ny_) % ny_;
      if (std::find(rows, rows + nrows, r) == rows + nrows) rows[nrows++] = r;
    }
    scratch_.clear();
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = cx + dx;
      if (x < 0 || x >= nx) continue;
      for (int k = 0; k < nrows; ++k) {
        const std::size_t c = static_cast<std::size_t>(x) * ny_ + rows[k];
        for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
          const std::uint32_t j = cell_items_[s];
          if (j <= i) continue;
          const Vec3 d = positions[j] - positions[i];
          // nearest periodic image in y
          const double shift = -width_ * std::round(d.y() / width_);
          const double dy = d.y() + shift;
          if (d.x() * d.x() + dy * dy + d.z() * d.z() < reach2)
            scratch_.push_back({static_cast<std::uint32_t>(i), j, shift});
        }
      }
    }
    std::sort(scratch_.begin(), scratch_.end(),
              [](const CandidatePair& p, const CandidatePair& q) { return p.b < q.b; });
    pairs.insert(pairs.end(), scratch_.begin(), scratch_.end());
  }
}

}  // namespace pancake
