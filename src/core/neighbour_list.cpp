#include "core/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "core/state.hpp"

namespace pancake {

namespace {

// the grid needs two listed distances across the width (one nearest image)
double usable_skin(double reach, double width, double skin) {
  return std::max(0.0, std::min(skin, 0.5 * width - reach));
}

}  // namespace

NeighbourList::NeighbourList(double reach, double width, double skin)
    : reach_(reach),
      width_(width),
      skin_(usable_skin(reach, width, skin)),
      grid_(reach + usable_skin(reach, width, skin), width) {}

bool NeighbourList::must_rebuild(const std::vector<Vec3>& positions,
                                 const std::vector<std::uint32_t>& ids) const {
  const std::size_t n = positions.size();
  if (skin_ <= 0.0 || n != reference_.size() || ids != ids_) return true;
  // Each floe within half the skin of where it was: a pair now within reach was within
  // reach + skin then. A little short of half, so that round-off in the distances cannot
  // lose a pair; a non-finite position fails the comparison and rebuilds. A floe that crossed
  // the periodic seam has moved by its displacement's nearest image, not by the width: the
  // pairs' distances are between nearest images, which the wrap does not change (in a pile of
  // 10^4 floes, some floe crosses the seam every few steps, and each crossing rebuilt the list)
  const double limit2 = 0.2401 * skin_ * skin_;  // (0.49 skin)^2
  const Vec3* x = positions.data();
  const Vec3* x0 = reference_.data();
  const double width = width_;
  auto moved_far = [x, x0, limit2, width](std::size_t i) {
    const Vec3 d = x[i] - x0[i];
    if (d.squaredNorm() <= limit2) return false;
    // moved far, or across the seam: the nearest image's |dy|, without a branch (exact while
    // |dy| < 1.5 width, more beyond, never less, which can only rebuild once more)
    const double ady = std::abs(d.y());
    const double dy = std::min(ady, width - ady);
    return !(d.x() * d.x() + dy * dy + d.z() * d.z() <= limit2);
  };
  bool far = false;
  if (parallel_loop(n)) {  // as PANCAKE_FOR_EACH_INDEX, with a reduction
#pragma omp parallel for schedule(static) reduction(|| : far)
    for (std::size_t i = 0; i < n; ++i) far = far || moved_far(i);
  } else {
    for (std::size_t i = 0; i < n && !far; ++i) far = moved_far(i);
  }
  return far;
}

void NeighbourList::rebuild(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& ids) {
  // the same floes in the same slots: each pair learns its place in the old list
  matched_ = keep_places_ && rebuilds_ > 0 && positions.size() == reference_.size() && ids == ids_;
  grid_.find_pairs(positions, listed_, matched_);
  reference_ = positions;
  ids_ = ids;
  ++rebuilds_;
}

void NeighbourList::filter(const std::vector<Vec3>& positions, std::size_t first, std::size_t last,
                           std::vector<CandidatePair>& out) const {
  // the grid's own test (BroadPhase::pairs_of), term for term: the same pairs and shifts
  const double reach2 = reach_ * reach_;
  const double width = width_;  // in a local: the stores into `out` might alias a member
  const CandidatePair* listed = listed_.data();
  const Vec3* x = positions.data();
  auto one = [&](std::size_t k) {
    const CandidatePair& c = listed[k];
    const Vec3 d = x[c.b] - x[c.a];
    const double shift = image_shift(d.y(), width);
    const double dy = d.y() + shift;
    if (d.x() * d.x() + dy * dy + d.z() * d.z() < reach2)
      out.push_back({c.a, c.b, shift, static_cast<std::uint32_t>(k)});
  };
  // two pairs at a time, their squared distances in the lanes of packed operations, while
  // neither is across the seam (less than a quarter of the width apart in y, where
  // image_shift is a zero that leaves dy as it is: the same sums, to the bit); a pair across
  // it takes the one-at-a-time test
  const double quarter = 0.25 * width;
  std::size_t k = first;
  for (; k + 2 <= last; k += 2) {
    const CandidatePair& c0 = listed[k];
    const CandidatePair& c1 = listed[k + 1];
    const Vec3 d0 = x[c0.b] - x[c0.a];
    const Vec3 d1 = x[c1.b] - x[c1.a];
    const Eigen::Array2d dy(d0.y(), d1.y());
    if (!(dy.abs() < quarter).all()) {
      one(k);
      one(k + 1);
      continue;
    }
    const Eigen::Array2d dx(d0.x(), d1.x()), dz(d0.z(), d1.z());
    const Eigen::Array2d r2 = dx * dx + dy * dy + dz * dz;
    if (r2[0] < reach2) out.push_back({c0.a, c0.b, image_shift(d0.y(), width), static_cast<std::uint32_t>(k)});
    if (r2[1] < reach2) out.push_back({c1.a, c1.b, image_shift(d1.y(), width), static_cast<std::uint32_t>(k + 1)});
  }
  if (k < last) one(k);
}

void NeighbourList::moved(double bound) {
  reported_ += bound;
  has_report_ = true;
}

void NeighbourList::update(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& ids) {
  moved_since_rebuild_ = has_report_ ? moved_since_rebuild_ + reported_ : std::numeric_limits<double>::infinity();
  reported_ = 0.0;
  has_report_ = false;
  // (an infinite sum compares false: every floe is tested)
  if (moved_since_rebuild_ < 0.45 * skin_ && skipped_ < 1024 && positions.size() == reference_.size() &&
      ids == ids_) {
    ++skipped_;
    ++tests_skipped_;
    return;
  }
  skipped_ = 0;
  if (must_rebuild(positions, ids)) {
    rebuild(positions, ids);
    moved_since_rebuild_ = 0.0;
  }
}

void NeighbourList::pairs_of_floes(const std::vector<Vec3>& positions, std::uint32_t first,
                                   std::uint32_t last, std::vector<CandidatePair>& out) const {
  // the list is sorted by (a, b)
  auto by_a = [](const CandidatePair& c, std::uint32_t a) { return c.a < a; };
  const auto begin = std::lower_bound(listed_.begin(), listed_.end(), first, by_a);
  const auto end = std::lower_bound(begin, listed_.end(), last, by_a);
  out.clear();
  filter(positions, static_cast<std::size_t>(begin - listed_.begin()), static_cast<std::size_t>(end - listed_.begin()), out);
}

void NeighbourList::find_pairs(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& ids,
                               std::vector<CandidatePair>& pairs) {
  // one thread: the stepping code filters per block of floes (pairs_of_floes) instead
  update(positions, ids);
  pairs.clear();
  filter(positions, 0, listed_.size(), pairs);
}

}  // namespace pancake
