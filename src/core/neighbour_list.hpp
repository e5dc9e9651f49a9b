// Neighbour list (Verlet list with a skin): the broad phase's grid lists the pairs within
// reach + skin once, and each step only filters that list by the current distances, until a
// floe has moved half the skin (or the floes present changed). The pairs returned are exactly
// those the grid would find this step, in the same order with the same image shifts, so the
// list changes the cost of a step, never its result.
#pragma once

#include <cstdint>
#include <vector>

#include "core/broad_phase.hpp"
#include "core/parallel.hpp"
#include "core/vec.hpp"

namespace pancake {

class NeighbourList {
 public:
  // reach: centre distance below which two floes may touch, m; width: period in y, m;
  // skin: extra distance listed, m (cut to what the width allows; 0 rebuilds every step)
  NeighbourList(double reach, double width, double skin);

  // pairs (a < b) within reach, sorted by (a, b), with the nearest periodic image; ids name
  // the floe in each slot, so that a change of the floes present rebuilds the list (filtered
  // on the calling thread; the stepping code uses update and pairs_of_floes per thread)
  void find_pairs(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& ids,
                  std::vector<CandidatePair>& pairs);

  // the same in two parts, for callers that split the floes among threads: rebuild the list
  // if it is due, then (on any thread, concurrently) the pairs whose first floe is in slots
  // [first, last), in order; over consecutive slot ranges they join into find_pairs' list
  void update(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& ids);
  // Every floe has moved at most `bound` (m, to its nearest periodic image) since the last
  // update. While the bounds reported since the last rebuild add up to less than 0.45 of the
  // skin, no floe can be near half of it, and update skips its floe-by-floe test (the result
  // is the same: it would have found every floe within 0.49 of the skin). An update with no
  // report before it takes the positions as unknown and tests every floe until the next
  // rebuild; so does one after 1024 skipped tests in a row, which bounds the round-off of the
  // positions' sums that the reports leave out (1024 steps of 2^-53 |x| each, nothing against
  // 0.04 of any skin). A caller that moves floes without saying so must report +inf.
  void moved(double bound);
  void pairs_of_floes(const std::vector<Vec3>& positions, std::uint32_t first, std::uint32_t last,
                      std::vector<CandidatePair>& out) const;

  double reach() const { return reach_; }
  double skin() const { return skin_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  std::uint64_t tests_skipped() const { return tests_skipped_; }  // updates that moved() let skip their test
  // pairs listed at the last rebuild; a returned pair's `listed` is its place among them, the
  // same from one rebuild to the next
  std::size_t listed_count() const { return listed_.size(); }
  // listed pair k's place in the list before the last rebuild, where that rebuild kept the
  // floes in their slots and the list held the pair with the same image shift, else
  // not_listed: what a caller knows of each listed pair can outlive a rebuild
  // whether a rebuild finds each pair's old place (listed_before; on by default: a caller that
  // keeps nothing per pair turns it off)
  void keep_places(bool on) { keep_places_ = on; }
  const CandidatePair& pair(std::size_t k) const { return listed_[k]; }  // a and b of listed pair k
  std::uint32_t listed_before(std::size_t k) const { return matched_ ? listed_[k].listed : not_listed; }

 private:
  bool must_rebuild(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& ids) const;
  void rebuild(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& ids);
  // the pairs of list entries [first, last) within reach now, appended to out
  void filter(const std::vector<Vec3>& positions, std::size_t first, std::size_t last,
              std::vector<CandidatePair>& out) const;

  double reach_, width_, skin_;
  BroadPhase grid_;                     // with reach + skin
  std::vector<CandidatePair> listed_;   // pairs within reach + skin at the last rebuild
  std::vector<Vec3> reference_;         // positions at the last rebuild
  std::vector<std::uint32_t> ids_;      // floes at the last rebuild
  std::uint64_t rebuilds_ = 0;
  bool matched_ = false;                // the last rebuild matched the pairs (listed_before)
  bool keep_places_ = true;
  double moved_since_rebuild_ = 0.0;    // m, the reports' sum (+inf: unknown)
  double reported_ = 0.0;               // m, reported since the last update
  bool has_report_ = false;
  int skipped_ = 0;                     // tests skipped in a row
  std::uint64_t tests_skipped_ = 0;
};

// What a caller keeps for each listed pair, moved to the pairs' places after a rebuild
// (from(k): NeighbourList::listed_before): values[k] = values[from(k)] for every k < count
// where from(k) != not_listed, else `none`, in place, after touch(k, values[from(k)]) for
// each listed k. from is increasing where listed, so a value moving down (from(k) > k) is
// read from a place whose own value moves down too (from(from(k)) > from(k)), and the moves
// down, made upward, read each place before it is written; the moves up, made downward,
// likewise; the places with nothing to take are written last. On the threads: each takes a
// stretch [k0, k1) of the places, touches the values its places take (each value is taken by
// one place at most) and copies those that lie outside its stretch: from below it for its
// first few places (moves up), from above it for its last few (moves down), as many as the
// list's shift at each end. Once all have, each moves its own stretch as above, reading the
// copies for the values from outside. outside: each thread's copies (scratch). (At a pile's
// rebuild the pairs' numbers lie in the caches of the threads that found them: moved by one
// thread, they were 1% of the pile's step.)
template <class T, class From, class Touch>
void move_to_new_places(std::vector<T>& values, std::size_t count, const From& from, const T& none, const Touch& touch,
                        std::vector<Padded<std::vector<T>>>& outside) {
  const int threads = count >= parallel_min_floes ? max_threads() : 1;
  if (static_cast<int>(outside.size()) < threads) outside.resize(static_cast<std::size_t>(threads));
  T* v = values.data();
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const std::size_t t = static_cast<std::size_t>(thread_index()), nt = static_cast<std::size_t>(thread_count());
    const std::size_t k0 = count * t / nt, k1 = count * (t + 1) / nt;
    std::vector<T>& copies = outside[t].value;
    copies.clear();
    std::size_t from_below = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t f = from(k);
      if (f == not_listed) continue;
      touch(k, v[f]);
      if (f < k0) ++from_below;
      if (f < k0 || f >= k1) copies.push_back(v[f]);
    }
#pragma omp barrier
    std::size_t above = from_below;  // the copies from above, in order of the places
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t f = from(k);
      if (f != not_listed && f > k) v[k] = f >= k1 ? copies[above++] : v[f];
    }
    std::size_t below = from_below;  // the copies from below, in reverse
    for (std::size_t k = k1; k-- > k0;) {
      const std::uint32_t f = from(k);
      if (f != not_listed && f < k) v[k] = f < k0 ? copies[--below] : v[f];
    }
    for (std::size_t k = k0; k < k1; ++k)
      if (from(k) == not_listed) v[k] = none;
  }
}

}  // namespace pancake
