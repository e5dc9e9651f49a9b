#include "core/state.hpp"

namespace pancake {

void FloeArrays::push_back(std::uint32_t new_id, const Vec3& x, const Quat& q, const Vec3& v,
                           const Vec3& w, bool is_fixed) {
  id.push_back(new_id);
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
  compact(position, flags);
  compact(orientation, flags);
  compact(velocity, flags);
  compact(angular_velocity, flags);
  compact(force, flags);
  compact(torque, flags);
  compact(fixed, flags);
}

void FloeArrays::reserve(std::size_t n) {
  id.reserve(n);
  position.reserve(n);
  orientation.reserve(n);
  velocity.reserve(n);
  angular_velocity.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  fixed.reserve(n);
}

}  // namespace pancake
