// Buoyancy (SPEC §3, paper eqs 6-7): hydrostatic pressure over the wetted surface.
//
// With the water surface taken as its tangent plane at the floe, the divergence theorem gives
// F = rho_w g V_sub (-d eta/dx, 0, 1) and the moment (r_B - r_c) x F, where V_sub and r_B are
// the volume and centroid of the floe below that plane. Axisymmetry leaves two variables: the
// signed distance h of the floe centre above the plane (along its normal N) and the tilt
// between the floe axis and N. Three evaluators sit behind one interface: exact quadrature
// below the plane, a table in (h, tilt) (the default), and a reference over the true curved
// surface for measuring the tangent-plane model itself.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "core/effects/effect.hpp"
#include "core/effects/waves.hpp"
#include "core/floe_shape.hpp"
#include "core/scene.hpp"

namespace pancake {

// The part of a floe below a plane. Frame: N the plane's unit normal (up), T the unit vector
// in the plane along the floe axis' projection (so axis = cos(tilt) N + sin(tilt) T). The
// centroid of the submerged part is the floe centre + offset_t T + offset_n N.
struct Submerged {
  double volume = 0.0;    // m^3
  double offset_t = 0.0;  // m
  double offset_n = 0.0;  // m
};

class BuoyancyEvaluator {
 public:
  virtual ~BuoyancyEvaluator() = default;
  // h: signed distance of the centre above the plane (m); the tilt, in [0, pi/2], by its sine
  // and cosine (a unit pair: the floe's axis along the plane and along its normal), which is
  // how the simulation knows it, without trigonometry
  virtual Submerged below_plane(double h, double sin_tilt, double cos_tilt) const = 0;
  // the same with the tilt in rad
  Submerged below_plane(double h, double tilt) const { return below_plane(h, std::sin(tilt), std::cos(tilt)); }
};

// quadrature over the floe below the plane, split where the integrand has kinks
class ExactBuoyancy final : public BuoyancyEvaluator {
 public:
  explicit ExactBuoyancy(const FloeShape& shape) : shape_(shape) {}
  using BuoyancyEvaluator::below_plane;
  Submerged below_plane(double h, double sin_tilt, double cos_tilt) const override;

 private:
  FloeShape shape_;
};

// table over h in [-e, e], e = r1 sin(tilt) + r2 the floe's half extent along the plane normal
// (outside: empty or full, exact), and tilt in [0, pi/2], resolution (n_h, n_tilt), built with
// ExactBuoyancy; bicubic Catmull-Rom interpolation keeps force and moment smooth (C1). Its
// coordinates are half-angle tangents of the cut and the tilt, so that a lookup takes square
// roots and divisions, no trigonometry (buoyancy.cpp)
class TableBuoyancy final : public BuoyancyEvaluator {
 public:
  TableBuoyancy(const FloeShape& shape, int n_h, int n_tilt);
  using BuoyancyEvaluator::below_plane;
  Submerged below_plane(double h, double sin_tilt, double cos_tilt) const override;

 private:
  FloeShape shape_;
  int n_h_, n_tilt_;
  std::vector<double> volume_, moment_t_, moment_n_;  // V, V offset_t, V offset_n at the nodes
};

struct ForceMoment {
  Vec3 force = Vec3::Zero();   // N
  Vec3 moment = Vec3::Zero();  // N m about the floe centre
};

// the tangent-plane model for one floe, with the wave at time t or the wave already sampled at
// the centre's x
ForceMoment buoyancy_tangent_plane(const BuoyancyEvaluator& evaluator, const Vec3& centre,
                                   const Quat& orientation, const Wave& wave, double t,
                                   double water_density, double g);
ForceMoment buoyancy_tangent_plane(const BuoyancyEvaluator& evaluator, const Vec3& centre,
                                   const Quat& orientation, const Wave::Sample& surface,
                                   double water_density, double g);

// reference: pressure rho_w g (eta(x) - z) integrated over the true curved surface
// (volume form: rho_w g times the integral of (-eta'(x), 0, 1) over the floe below eta)
ForceMoment buoyancy_curved_reference(const FloeShape& shape, const Vec3& centre,
                                      const Quat& orientation, const Wave& wave, double t,
                                      double water_density, double g);

std::unique_ptr<BuoyancyEvaluator> make_buoyancy_evaluator(const WaterConfig& water,
                                                           const FloeShape& shape);

class Buoyancy final : public Effect {
 public:
  Buoyancy(const WaterConfig& water, const FloeShape& shape, const Wave& wave, double g);
  std::string name() const override { return "buoyancy"; }
  LedgerTerm ledger_term() const override { return LedgerTerm::buoyancy; }
  void apply(const EffectContext& ctx, FloeArrays& floes) override;
  double power(const FloeArrays& floes) const override;
  const BuoyancyEvaluator& evaluator() const { return *evaluator_; }

 private:
  double density_, g_;
  Wave wave_;
  std::unique_ptr<BuoyancyEvaluator> evaluator_;
  std::vector<Vec3> force_, moment_;  // of the last apply, per floe
};

}  // namespace pancake
