// The state of every floe, as plain arrays indexed by floe slot (structure of arrays).
//
// A floe's id is its name, for the outputs and messages, and never changes. Its key orders the
// slots: keys increase along the slots, so contact lists built in slot order are in key order
// (the contact history is sorted by keys and matched against them). Floes that leave are
// erased in place, new floes get larger keys at the end, and a reorder (the world puts the
// floes in space order from time to time, so that neighbours lie near each other in memory)
// numbers the keys anew from 0.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace pancake {

struct FloeArrays {
  std::vector<std::uint32_t> id;
  std::vector<std::uint32_t> key;      // increasing along the slots
  std::uint32_t next_key = 0;          // the next floe's: above every key given so far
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
  // slot k takes the floe of slot order[k] (a permutation), in place, and the keys are 0, 1,
  // ... again; scratch: a byte per floe (nothing is allocated once it has that many)
  void reorder(const std::vector<std::uint32_t>& order, std::vector<std::uint8_t>& scratch);
  void reserve(std::size_t n);
};

// the slots in increasing id order, as the outputs list the floes (the slots themselves are in
// key order, which after a reorder is space order)
std::vector<std::uint32_t> slots_by_id(const FloeArrays& floes);

// axis (body z) of a floe in the world frame
inline Vec3 floe_axis(const Quat& q) { return q * Vec3::UnitZ(); }

}  // namespace pancake
