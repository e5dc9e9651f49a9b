// Vector and rotation types of the simulation core (Eigen, fixed size, no allocation).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pancake {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;  // unit, body -> world

inline Vec3 to_vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// p + Vec3(0, dy, 0) to the bit (x + 0 and z + 0 included, which turn a -0 into +0), without
// the shift vector: built in memory, it was stored as three doubles and read back as a pair,
// which the store buffer cannot forward, and each periodic image cost a stall of some ten
// cycles in the contact loops
inline Vec3 shifted_in_y(const Vec3& p, double dy) { return Vec3(p.x() + 0.0, p.y() + dy, p.z() + 0.0); }

}  // namespace pancake
