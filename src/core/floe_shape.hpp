// Sphero-disk geometry: a flat disk of radius r1 dilated by a sphere of radius r2.
//
// Thickness h = 2 r2, diameter d = 2 (r1 + r2); r1 = 0 is a sphere. The body frame has z along
// the floe's axis. Mass properties are exact for this shape (not a cylinder's).
#pragma once

#include "core/vec.hpp"

namespace pancake {

struct FloeShape {
  double r1 = 0.0;       // m, radius of the flat core disk
  double r2 = 0.0;       // m, radius of the dilating sphere (half the thickness)
  double density = 0.0;  // kg/m^3

  double volume = 0.0;        // m^3
  double mass = 0.0;          // kg
  Vec3 inertia{0, 0, 0};      // kg m^2, principal moments (Ixx = Iyy in the plane, Izz about the axis)
  double face_area = 0.0;     // m^2, pi (r1 + r2)^2: the area the paper's drag uses
  double waterline_area = 0.0;  // m^2, horizontal section through the centre of a flat floe

  double diameter() const { return 2.0 * (r1 + r2); }
  double thickness() const { return 2.0 * r2; }
  double outer_radius() const { return r1 + r2; }
};

// exact shape from the scene's diameter, thickness and density (diameter >= thickness > 0)
FloeShape make_floe_shape(double diameter, double thickness, double density);

// volume of a sphero-disk (Pappus: cylinder plus the outer half of a solid torus)
double sphero_disk_volume(double r1, double r2);

}  // namespace pancake
