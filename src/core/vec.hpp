// Vector and rotation types of the simulation core (Eigen, fixed size, no allocation).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pancake {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;  // unit, body -> world

inline Vec3 to_vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace pancake
