// The state of every floe, as plain arrays indexed by floe slot (structure of arrays).
//
// Slots are kept in increasing id order: floes that leave are erased in place and new floes
// get larger ids at the end, so sorting by slot is sorting by id, and contact lists built in
// slot order are deterministic.
#pragma once

#include <cstdint>
#include <vector>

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

// axis (body z) of a floe in the world frame
inline Vec3 floe_axis(const Quat& q) { return q * Vec3::UnitZ(); }

}  // namespace pancake
