// The plane progressive wave of paper eqs 4 and 7 (deep water): one implementation shared by
// the simulation (buoyancy, drag) and the renderer (the water surface).
#pragma once

#include <cmath>
#include <numbers>

#include "core/vec.hpp"

namespace pancake {

struct Wave {
  double height = 0.0;  // m, H crest to trough (0: calm water)
  double length = 100.0;  // m, L
  double g = 9.81;      // m/s^2

  double k() const { return 2.0 * std::numbers::pi / length; }
  double omega() const { return std::sqrt(g * k()); }  // deep-water dispersion
  double period() const { return 2.0 * std::numbers::pi / omega(); }
  double phase(double x, double t) const { return k() * x - omega() * t; }

  // surface elevation eta = H/2 cos(kx - wt), m
  double elevation(double x, double t) const { return 0.5 * height * std::cos(phase(x, t)); }
  // d eta / dx
  double slope(double x, double t) const { return -0.5 * height * k() * std::sin(phase(x, t)); }
  // water velocity at the surface: U = H w/2 cos(kx - wt), W = H w/2 sin(kx - wt)
  Vec3 velocity(double x, double t) const {
    const double a = 0.5 * height * omega();
    const double p = phase(x, t);
    return {a * std::cos(p), 0.0, a * std::sin(p)};
  }

  // all of the above at one point, from one sine and cosine (the hot loops want several)
  struct Sample {
    double elevation;  // m
    double slope;      // d eta / dx
    Vec3 velocity;     // m/s
  };
  Sample sample(double x, double t) const {
    const double kk = k(), w = std::sqrt(g * kk);
    const double p = kk * x - w * t;
    const double c = std::cos(p), s = std::sin(p);
    const double a = 0.5 * height * w;
    return {0.5 * height * c, -0.5 * height * kk * s, Vec3(a * c, 0.0, a * s)};
  }
};

}  // namespace pancake
