// The paper's buoyancy table: four variables instead of two.
//
// Hopkins & Shen tabulate the submerged volume and its centroid against the depth of the floe
// centre below the surface, the tilt of the floe axis from vertical, the azimuth of the axis
// about vertical and the inclination of the wave surface. For an axisymmetric floe under a
// tangent plane two of these are redundant (BuoyancyEvaluator's (h, tilt) form), so this table
// is not used by the simulation: it exists so that the accuracy study can measure what the
// paper's choice costs in memory and error for a given number of nodes. Nodes come from
// ExactBuoyancy; between them the table interpolates multilinearly, as a lookup table of the
// paper's day would.
#pragma once

#include <array>
#include <vector>

#include "core/effects/buoyancy.hpp"

namespace pancake {

class Table4Buoyancy {
 public:
  // nodes: (depth, tilt, azimuth, inclination), each >= 2; max_inclination (rad) bounds the
  // surface slopes tabulated (the paper's steepest wave: atan(pi H / L)); steeper ones clamp
  Table4Buoyancy(const FloeShape& shape, std::array<int, 4> nodes, double max_inclination);

  // force and moment about the centre on one floe, as buoyancy_tangent_plane gives them
  ForceMoment evaluate(const Vec3& centre, const Quat& orientation, const Wave& wave, double t,
                       double water_density, double g) const;

  std::size_t node_count() const { return volume_.size(); }

 private:
  FloeShape shape_;
  std::array<int, 4> n_;
  double max_depth_, max_inclination_;
  // per node: V and the first moment V (r_B - r_c) in world axes (x along the wave, z up)
  std::vector<double> volume_, moment_x_, moment_y_, moment_z_;
  std::size_t index(int i, int j, int k, int l) const {
    return ((static_cast<std::size_t>(l) * n_[2] + k) * n_[1] + j) * n_[0] + i;
  }
};

}  // namespace pancake
