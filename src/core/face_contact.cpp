#include "core/face_contact.hpp"

#include <cmath>
#include <numbers>

namespace pancake {

const FaceQuadrature& face_quadrature() {
  static const FaceQuadrature q = [] {
    FaceQuadrature f;
    // 2/3 (1/2)^2 + 1/3 = 1/2: the unit disk's integral of r^2 over its area
    for (int i = 0; i < FaceQuadrature::count; ++i) {
      const bool inner = i < FaceQuadrature::inner;
      const int m = inner ? FaceQuadrature::inner : FaceQuadrature::rim;
      const int j = inner ? i : i - FaceQuadrature::inner;
      // the inner ring half a step round from the rim's points
      const double t = 2.0 * std::numbers::pi * (j + (inner ? 0.5 : 0.0)) / m;
      const double r = inner ? 0.5 : 1.0;
      f.x[i] = r * std::cos(t);
      f.y[i] = r * std::sin(t);
      f.weight[i] = (inner ? 2.0 / 3.0 : 1.0 / 3.0) / m;
    }
    return f;
  }();
  return q;
}

}  // namespace pancake
