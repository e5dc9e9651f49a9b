// The state of every floe, as plain arrays indexed by floe slot (structure of arrays).
//
// Slots are kept in increasing id order: floes that leave are erased in place and new floes
// get larger ids at the end, so sorting by slot is sorting by id, and contact lists built in
// slot order are deterministic.
#pragma once

#include <cstdint>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec.hpp"

namespace pancake {

struct FloeArrays {
  std::vector<std::uint32_t> id;
  std::vector<Vec3> position;          // m, centre
  std::vector<Quat> orientation;       // body -> world, unit
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s, world frame
  std::vector<Vec3> force;             // N, world, summed this step
  std::vector<Vec3> torque;            // N m, world, about the centre
  std::vector<std::uint8_t> fixed;     // 1: never moves

  std::size_t size() const { return id.size(); }

  void push_back(std::uint32_t new_id, const Vec3& x, const Quat& q, const Vec3& v, const Vec3& w,
                 bool is_fixed);
  // erase the slots whose flag is set, keeping the order of the rest
  void erase_flagged(const std::vector<std::uint8_t>& flags);
  void reserve(std::size_t n);
};

// below this many floes a per-floe loop runs on one thread: starting threads would cost more
// than the loop (results never depend on it: each floe is computed on its own)
inline constexpr std::size_t parallel_min_floes = 256;

// whether a per-floe loop over n floes opens an OpenMP region: enough floes, and more than one
// thread to share them
inline bool parallel_loop(std::size_t n) { return n >= parallel_min_floes && max_threads() > 1; }

// for (std::size_t i = 0; i < count; ++i) BODY, on the threads in static blocks when
// `parallel`, else as a plain loop. An OpenMP `if` clause that is false still starts a team of
// one, and ends it in a barrier whose release is a futex system call: about 10% of a sphere's
// step on one thread, over the six loops. Each i must be computed on its own, so the bits do
// not depend on the thread count. BODY is a braced block (`continue` works as in any loop); a
// macro and not a function taking a lambda, as a lambda's captures are reloaded after each of
// Eigen's stores, which may alias anything, and a body called from two loops is not inlined.
#define PANCAKE_FOR_EACH_INDEX(parallel, i, count, ...)                 \
  do {                                                                 \
    const std::size_t pancake_count_ = (count);                        \
    if (parallel) {                                                    \
      _Pragma("omp parallel for schedule(static)")                     \
      for (std::size_t i = 0; i < pancake_count_; ++i) __VA_ARGS__     \
    } else {                                                           \
      for (std::size_t i = 0; i < pancake_count_; ++i) __VA_ARGS__     \
    }                                                                  \
  } while (false)

// axis (body z) of a floe in the world frame
inline Vec3 floe_axis(const Quat& q) { return q * Vec3::UnitZ(); }

}  // namespace pancake
