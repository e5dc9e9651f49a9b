// Neighbour list (Verlet list with a skin): the broad phase's grid lists the pairs within
// reach + skin once, and each step only filters that list by the current distances, until a
// floe has moved half the skin (or the floes present changed). The pairs returned are exactly
// those the grid would find this step, in the same order with the same image shifts, so the
// list changes the cost of a step, never its result.
#pragma once

#include <cstdint>
#include <vector>

#include "core/broad_phase.hpp"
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

}  // namespace pancake
