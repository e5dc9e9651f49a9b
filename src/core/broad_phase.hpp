// Broad phase: a uniform grid of columns in x-y, periodic in y, in layers in z where the floes
// stand deep (a pile), that lists the floe pairs whose bounding spheres overlap. O(N) to build and to query; no allocation once warm.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec.hpp"

namespace pancake {

struct CandidatePair {
  std::uint32_t a;  // slot, a < b
  std::uint32_t b;  // slot
  double shift_y;   // m, added to b's y to bring it next to a across the periodic seam
  std::uint32_t listed = 0;  // the pair's place in the neighbour list (core/neighbour_list.hpp)
};

// CandidatePair::listed of a pair that no earlier list held (BroadPhase::find_pairs)
inline constexpr std::uint32_t not_listed = 0xFFFFFFFFu;

// std::round(x) to the bit, without the library call for |x| < 0.5: the turns of the period
// to the nearest image, -width round(dy / width), are zero for nearly every pair (SSE2 has no
// rounding instruction, and the call was 2% of a sphere layer's step)
inline double image_turns(double x) { return std::abs(x) < 0.5 ? std::copysign(0.0, x) : std::round(x); }

// the shift that brings b (dy = y_b - y_a) to a's nearest image, -width image_turns(dy / width),
// to the bit. A pair less than a quarter of the width apart in y is not across the seam: its
// quotient is below 1/2 whatever the rounding, so image_turns would give a zero with y's sign,
// and the division is skipped
inline double image_shift(double dy, double width) {
  return std::abs(dy) < 0.25 * width ? -width * std::copysign(0.0, dy) : -width * image_turns(dy / width);
}

class BroadPhase {
 public:
  // reach: centre distance below which two floes may touch (sum of outer radii), m;
  // width: period in y, m (must be at least 2 reach so that one image is nearest)
  BroadPhase(double reach, double width);

  // pairs sorted by (a, b), each once, with the nearest periodic image. match_previous: pairs
  // holds the pairs of an earlier call on the same floes in the same slots, and each pair
  // found gets in `listed` its place among them, where they held it with the same image
  // shift, else not_listed (so that what was known of a pair outlives the list; else
  // `listed` is 0)
  void find_pairs(const std::vector<Vec3>& positions, std::vector<CandidatePair>& pairs,
                  bool match_previous = false);

  double reach() const { return reach_; }

 private:
  // each pair of found (sorted by (a, b)) its place in previous, or not_listed
  static void match(const std::vector<CandidatePair>& previous, std::vector<CandidatePair>& found);
  // pairs (i, j > i) of the slots first..last-1, sorted by j for each i
  void pairs_of(const std::vector<Vec3>& positions, std::size_t first, std::size_t last, int nx,
                std::vector<CandidatePair>& out) const;

  double reach_, width_;
  int ny_ = 1;
  double cell_y_ = 0.0;
  double cell_x_ = 0.0;
  int nz_ = 1;
  double cell_z_ = 0.0;
  std::size_t ncells_ = 0;
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_, fill_;
  std::vector<Padded<std::vector<CandidatePair>>> per_thread_;
};

// y wrapped into [0, width)
inline double wrap_periodic(double y, double width) {
  double w = y - width * std::floor(y / width);
  return w >= width ? 0.0 : w;
}

}  // namespace pancake
