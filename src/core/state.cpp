#include "core/state.hpp"

#include <algorithm>
#include <numeric>

namespace pancake {

void FloeArrays::push_back(std::uint32_t new_id, const Vec3& x, const Quat& q, const Vec3& v,
                           const Vec3& w, bool is_fixed) {
  id.push_back(new_id);
  key.push_back(next_key++);
  position.push_back(x);
  orientation.push_back(q.normalized());
  velocity.push_back(is_fixed ? Vec3::Zero() : v);
  angular_velocity.push_back(is_fixed ? Vec3::Zero() : w);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  fixed.push_back(is_fixed ? 1 : 0);
}

namespace {
template <class T>
void compact(std::vector<T>& v, const std::vector<std::uint8_t>& flags) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!flags[i]) v[out++] = v[i];
  v.resize(out);
}
}  // namespace

void FloeArrays::erase_flagged(const std::vector<std::uint8_t>& flags) {
  compact(id, flags);
  compact(key, flags);
  compact(position, flags);
  compact(orientation, flags);
  compact(velocity, flags);
  compact(angular_velocity, flags);
  compact(force, flags);
  compact(torque, flags);
  compact(fixed, flags);
}

namespace {
// v[k] = v[order[k]] in place, one cycle of the permutation at a time (visited: scratch)
template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<std::uint8_t>& visited) {
  visited.assign(v.size(), 0);
  for (std::size_t start = 0; start < v.size(); ++start) {
    if (visited[start]) continue;
    const T first = v[start];
    std::size_t k = start;
    for (;;) {
      visited[k] = 1;
      const std::size_t from = order[k];
      if (from == start) break;
      v[k] = v[from];
      k = from;
    }
    v[k] = first;
  }
}
}  // namespace

void FloeArrays::reorder(const std::vector<std::uint32_t>& order, std::vector<std::uint8_t>& scratch) {
  permute(id, order, scratch);
  permute(position, order, scratch);
  permute(orientation, order, scratch);
  permute(velocity, order, scratch);
  permute(angular_velocity, order, scratch);
  permute(force, order, scratch);
  permute(torque, order, scratch);
  permute(fixed, order, scratch);
  for (std::size_t k = 0; k < key.size(); ++k) key[k] = static_cast<std::uint32_t>(k);
  next_key = static_cast<std::uint32_t>(key.size());
}

void FloeArrays::reserve(std::size_t n) {
  id.reserve(n);
  key.reserve(n);
  position.reserve(n);
  orientation.reserve(n);
  velocity.reserve(n);
  angular_velocity.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  fixed.reserve(n);
}

std::vector<std::uint32_t> slots_by_id(const FloeArrays& floes) {
  std::vector<std::uint32_t> slots(floes.size());
  std::iota(slots.begin(), slots.end(), 0u);
  if (!std::is_sorted(floes.id.begin(), floes.id.end()))
    std::sort(slots.begin(), slots.end(), [&](std::uint32_t a, std::uint32_t b) { return floes.id[a] < floes.id[b]; });
  return slots;
}

}  // namespace pancake
