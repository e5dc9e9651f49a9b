#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/effects/buoyancy.hpp"
#include "core/effects/drag.hpp"
#include "core/effects/gravity.hpp"
#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "core/placement.hpp"

namespace pancake {

namespace {

using Clock = std::chrono::steady_clock;

// s between top-ups of the inflow zone
constexpr double inflow_check_interval = 0.25;

// Every this many steps a world of at least reorder_min_floes floes puts its floes in space
// order (reorder_floes): a floe's neighbours then lie near it in memory, and each thread's
// block of slots is a region of the domain whose floes the other thread seldom touches. A
// pile's floes come from all over the layer, so in id order a contact's two floes lay
// anywhere in the arrays. Floes move little in relation to each other between two reorders;
// the reorder itself (a sort, and the neighbour list rebuilt) costs about a step
constexpr std::uint64_t reorder_interval = 1000;
constexpr std::size_t reorder_min_floes = 1024;
// and does so when more than one slot in this many holds a floe whose cell comes before the
// last slot's: a pile made from a layer in id order has about half its slots so, a layer put
// in order and drifting as a whole, or a sphere layer whose spheres are made row by row, under
// a sixth (such a layer gained nothing from its reorders, which rebuilt the neighbour list)
constexpr std::size_t reorder_disorder = 4;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

ContactLaw contact_law_for(const ContactConfig& c) {
  ContactLaw law;
  law.stiffness_n = c.stiffness;
  law.stiffness_t = c.tangential_ratio * c.stiffness;
  law.friction = c.friction;
  law.damping_ratio = damping_ratio_for_restitution(c.restitution);
  return law;
}

}  // namespace

MassModel mass_model_for(const Scene& scene, const FloeShape& shape) {
  MassModel m;
  m.mass = shape.mass;
  m.translational_mass = shape.mass * (1.0 + (scene.added_mass ? scene.added_mass->coefficient : 0.0));
  m.inertia = shape.inertia;
  return m;
}

TimeStepInfo time_step_for(const Scene& scene, const FloeShape& shape, const MassModel& mass) {
  TimeStepInfo info;
  if (scene.contact) {
    const ContactLaw law = contact_law_for(*scene.contact);
    const double k = law.stiffness_n;
    // head-on pair: effective mass m/2 (with added mass)
    const double m_pair = 0.5 * mass.translational_mass;
    info.contact_period =
        contact_duration_for_damping_ratio(law.damping_ratio) * std::sqrt(m_pair / k);
    // stiffest mode: a face contact at the rim couples translation and tilt of both floes,
    // inverse effective mass 2/m + 2 R^2/Ixx; central differences with damping ratio zeta
    // are stable for dt < 2/omega (sqrt(1 + zeta^2) - zeta)
    const double r = shape.outer_radius();
    const double w = 2.0 / mass.translational_mass + 2.0 * r * r / mass.inertia.x();
    const double omega = std::sqrt(k * w);
    const double c = law.viscosity(m_pair);
    const double zeta = c * std::sqrt(w / k) / 2.0;
    info.critical = 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
    info.limited_by = "the contact stiffness and damping";
  }
  if (scene.water) {
    // the hydrostatic springs of a floating floe: heave, k = rho_w g A over the waterplane
    // (pi R^2) against the mass with added mass, and pitch, k = rho_w g pi R^4 / 4 (the
    // waterplane's second moment) against Ixx; central differences are stable for dt < 2/omega
    const double r = shape.outer_radius();
    const double g = scene.gravity ? scene.gravity->g : 9.81;
    const double rho_g = scene.water->density * g;
    const double omega_heave = std::sqrt(rho_g * std::numbers::pi * r * r / mass.translational_mass);
    const double omega_pitch = std::sqrt(rho_g * std::numbers::pi * r * r * r * r / 4.0 / mass.inertia.x());
    const double water_critical = 2.0 / std::max(omega_heave, omega_pitch);
    if (!(info.critical > 0.0) || water_critical < info.critical) {
      info.critical = water_critical;
      info.limited_by = "the buoyancy (heave and pitch on the hydrostatic spring)";
    }
  }
  if (scene.run.dt) {
    info.automatic = false;
    info.chosen = *scene.run.dt;
    if (info.critical > 0.0 && info.chosen >= info.critical) {
      std::ostringstream msg;
      msg << "run.dt: " << info.chosen << " s is past the stability limit " << info.critical << " s of "
          << info.limited_by;
      if (info.contact_period > 0.0) msg << " (contact period " << info.contact_period << " s)";
      msg << "; use a smaller dt or leave it out to choose "
          << (info.contact_period > 0.0 ? info.contact_period * auto_dt_fraction
                                        : std::min(0.01, scene.output.series_interval / 10.0))
          << " s";
      throw InputError(msg.str());
    }
  } else if (info.contact_period > 0.0) {
    info.chosen = info.contact_period * auto_dt_fraction;
  } else {
    // nothing stiff in the scene: resolve the output interval
    info.chosen = std::min(0.01, scene.output.series_interval / 10.0);
  }
  return info;
}

double face_parallel_cos_for(double face_angle_degrees, const FloeShape& shape) {
  // 0: no face angle, every contact a single point (a cosine no |cos| reaches)
  if (!(face_angle_degrees > 0.0) || !(shape.r1 > 0.0)) return 2.0;
  const double limit = std::asin(std::min(1.0, shape.r2 / shape.r1));
  return std::cos(std::min(face_angle_degrees * std::numbers::pi / 180.0, limit));
}

World::World(const Scene& scene)
    : scene_(scene),
      shape_(make_floe_shape(scene.floes.diameter, scene.floes.thickness, scene.floes.density)),
      mass_(mass_model_for(scene, shape_)),
      dt_(time_step_for(scene, shape_, mass_)) {
  // floes: placed ones first, in file order, then the generated layer
  for (const FloePlacement& p : scene.floes.place) {
    const Quat q = Quat::FromTwoVectors(Vec3::UnitZ(), to_vec(p.normal).normalized());
    floes_.push_back(next_id_++, to_vec(p.position), q, to_vec(p.velocity), to_vec(p.angular_velocity),
                     p.fixed);
  }
  if (scene.floes.concentration) {
    const auto centres = random_layer(scene, shape_, floes_.position);
    for (const Vec3& c : centres)
      floes_.push_back(next_id_++, c, Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
  }
  for (auto& p : floes_.position) p.y() = wrap_periodic(p.y(), scene.domain.width);

  if (scene.contact) {
    std::optional<double> barrier;
    if (scene.barrier) barrier = scene.barrier->position;
    contacts_ = std::make_unique<ContactStage>(contact_law_for(*scene.contact), shape_, mass_,
                                               scene.domain.width, barrier, face_parallel_cos_for(scene.contact->face_angle, shape_));
  }
  // the water's effects feel gravity's g (or the standard one when the scene has none)
  const double g = scene.gravity ? scene.gravity->g : 9.81;
  wave_.g = g;
  if (scene.waves) {
    wave_.height = scene.waves->height;
    wave_.length = scene.waves->length;
  }
  if (scene.gravity) effects_.push_back(std::make_unique<Gravity>(scene.gravity->g));
  if (scene.water) {
    buoyancy_index_ = effects_.size();
    effects_.push_back(std::make_unique<Buoyancy>(*scene.water, shape_, wave_, g));
  }
  if (scene.drag) effects_.push_back(std::make_unique<Drag>(*scene.drag, scene.water->density, shape_, wave_));
  for (const auto& e : effects_) predict_all_ = predict_all_ || e->needs_velocities();
  // the floes covered by others are the effects' to read (apply_effects)
  if (contacts_) contacts_->track_covered(!effects_.empty());
  // a sphere's kick is the velocity predictor's (its damping loss can come from the forces),
  // and only effects booked by their power read the velocities after the kick
  kicks_can_run_on_ = mass_.isotropic();
  for (const auto& e : effects_) kicks_can_run_on_ = kicks_can_run_on_ && e->ledger_term() == LedgerTerm::potential;
  if (scene.inflow) {
    const double h_eq = scene.water ? equilibrium_height(shape_, scene.water->density) : 0.0;
    inflow_ = std::make_unique<Inflow>(*scene.inflow, scene.domain.width, shape_, wave_, h_eq, scene.run.seed);
  }
  for (const auto& e : effects_) times_.effects.emplace_back(e->name(), 0.0);

  compute_forces();
  ledger_.kinetic = kinetic_energy();
  ledger_.potential = potential_energy();
  ledger_.elastic = contacts_ ? contacts_->stats().elastic_energy : 0.0;
  ledger_.initial_total = ledger_.total();
  previous_potential_ = ledger_.potential;
}

void World::step(bool settle) {
  integrate_positions();
  apply_boundaries();
  if (steps_ % reorder_interval == 0 && floes_.size() >= reorder_min_floes) reorder_floes_if_disordered();
  compute_forces();
  if (!settle && kicks_can_run_on_) {
    // the ledger first, from the velocities the kick is about to give, which nothing else
    // reads before the next step's drift
    update_ledger(true);
    integrate_velocities_on();
    velocities_ahead_ = true;
  } else {
    integrate_velocities();
    update_ledger();
    velocities_ahead_ = false;
  }
  time_ += dt_.chosen;
  ++steps_;
}

void World::settle_velocities() {
  if (!velocities_ahead_) return;
  const double h = 0.5 * dt_.chosen;
  for (std::size_t i = 0; i < floes_.size(); ++i) {
    if (floes_.fixed[i]) continue;
    floes_.velocity[i] -= h * (1.0 / mass_.translational_mass) * floes_.force[i];
    floes_.angular_velocity[i] -= (h / mass_.inertia.z()) * floes_.torque[i];
  }
  velocities_ahead_ = false;
}

void World::compute_forces() {
  // the contacts are evaluated before the forces are cleared: unless an effect (drag) needs
  // every floe's predicted velocity, each contact predicts those of its two floes from their
  // last forces (the same numbers as the whole-array pass; a loose layer has few contacts).
  // The whole-array pass comes first: the contacts are evaluated as they are found
  if (predict_all_) predict_velocities();
  find_and_evaluate_contacts();
  // (the contacts' sum clears each floe's forces first, on the thread that sums them)
  if (!contacts_) clear_forces();
  sum_contacts();
  apply_effects();
}

void World::integrate_positions() {
  const auto t0 = Clock::now();
  // (already made with the last step's second, when that step ran on)
  if (!velocities_ahead_) kick(floes_, mass_, scene_.run.rotation, 0.5 * dt_.chosen);
  const Drift d = drift(floes_, mass_, scene_.run.rotation, dt_.chosen);
  positions_finite_ = d.positions_finite;
  if (contacts_) contacts_->floes_moved(d.bound);
  times_.integrate += seconds_since(t0);
}

void World::integrate_velocities() {
  const auto t0 = Clock::now();
  kick(floes_, mass_, scene_.run.rotation, 0.5 * dt_.chosen);
  velocities_finite_ = false;  // (this kick does not look)
  times_.integrate += seconds_since(t0);
}

void World::integrate_velocities_on() {
  const auto t0 = Clock::now();
  velocities_finite_ = kick_twice(floes_, mass_, 0.5 * dt_.chosen);
  times_.integrate += seconds_since(t0);
}

void World::apply_boundaries() {
  const auto t0 = Clock::now();
  // periodic seam in y
  const double w = scene_.domain.width;
  Vec3* position = floes_.position.data();
  PANCAKE_FOR_EACH_INDEX(parallel_loop(floes_.size()), i, floes_.size(), {
    double& y = position[i].y();
    if (y < 0.0 || y >= w) y = wrap_periodic(y, w);
  });
  // outflow and inflow at x = 0, a few times a second: floes drift far less than a diameter
  // in between
  if (inflow_ && time_ + dt_.chosen >= next_inflow_) {
    const double g = scene_.gravity ? scene_.gravity->g : 0.0;
    const Inflow::Exchange ex = inflow_->apply(floes_, next_id_, time_ + dt_.chosen, mass_, g);
    if (ex.added > 0) positions_finite_ = velocities_finite_ = false;  // the health check looks at all
    ledger_.work_boundary += ex.energy;
    ledger_.flowed += std::abs(ex.energy);
    next_inflow_ += inflow_check_interval;
  }
  times_.boundaries += seconds_since(t0);
}

std::size_t World::space_codes() {
  // cells one contact reach wide across x and y, from the least x, in strips across the
  // domain: by x's cell, then y's (on the paper's 8.75 m wide domain a floe's neighbours are
  // then within about a hundred slots of it; a Z-order curve over the same cells was 1% slower
  // in a pile on two threads). A floe whose position is not finite goes last (the health check
  // reports it)
  const double cell = 2.0 * shape_.outer_radius();
  double x0 = std::numeric_limits<double>::infinity();
  for (const Vec3& p : floes_.position)
    if (std::isfinite(p.x())) x0 = std::min(x0, p.x());
  const std::size_t n = floes_.size();
  auto cell_of = [cell](double v) {
    const double c = std::floor(v / cell);
    return c >= 0.0 && c < 65535.0 ? static_cast<std::uint32_t>(c) : 0xFFFFu;
  };
  reorder_codes_.resize(n);
  std::size_t descents = 0;
  std::uint64_t last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = floes_.position[i];
    const std::uint64_t code = p.allFinite() ? (std::uint64_t{cell_of(p.x() - x0)} << 16 | cell_of(p.y())) : ~std::uint32_t{0};
    if (code < last) ++descents;
    last = code;
    reorder_codes_[i] = code << 32 | static_cast<std::uint64_t>(i);  // ties in slot order
  }
  return descents;
}

void World::apply_space_order() {
  std::sort(reorder_codes_.begin(), reorder_codes_.end());
  const std::size_t n = floes_.size();
  reorder_order_.resize(n);
  bool same = true;
  for (std::size_t k = 0; k < n; ++k) {
    reorder_order_[k] = static_cast<std::uint32_t>(reorder_codes_[k] & 0xFFFFFFFFu);
    same = same && reorder_order_[k] == k;
  }
  if (same) return;
  // the history first, while the floes still hold their old keys
  if (contacts_) contacts_->floes_reordered(floes_.key, reorder_order_);
  floes_.reorder(reorder_order_, reorder_scratch_);
}

void World::reorder_floes() {
  const auto t0 = Clock::now();
  space_codes();
  apply_space_order();
  times_.boundaries += seconds_since(t0);
}

void World::reorder_floes_if_disordered() {
  const auto t0 = Clock::now();
  // a layer whose floes keep their places is left as it is: the reorder would rebuild the
  // neighbour list for little (in the sphere layer against LAMMPS, reordering every 1000 steps
  // cost 1%)
  if (space_codes() * reorder_disorder > floes_.size()) apply_space_order();
  times_.boundaries += seconds_since(t0);
}

void World::predict_velocities() {
  // Velocity Verlet knows v(n+1/2) when forces at n+1 are due; the dashpot and drag need
  // v(n+1). Half a kick with the last forces predicts it to second order.
  const auto t0 = Clock::now();
  pancake::predict_velocities(velocity_predictor(), floes_.size(), predicted_velocity_, predicted_angular_velocity_);
  times_.integrate += seconds_since(t0);
}

void World::clear_forces() {
  // all bits zero is 0.0: whole arrays at once, not a three-vector at a time
  std::memset(static_cast<void*>(floes_.force.data()), 0, floes_.force.size() * sizeof(Vec3));
  std::memset(static_cast<void*>(floes_.torque.data()), 0, floes_.torque.size() * sizeof(Vec3));
}

void World::find_and_evaluate_contacts() {
  if (!contacts_) return;
  const ContactStage::FindEvaluateSeconds t =
      predict_all_ ? contacts_->find_and_evaluate(floes_, predicted_velocity_, predicted_angular_velocity_, dt_.chosen)
                   : contacts_->find_and_evaluate(floes_, velocity_predictor(), dt_.chosen);
  times_.find_contacts += t.find;
  times_.contact_forces += t.evaluate;
}

void World::sum_contacts() {
  if (!contacts_) return;
  const auto t0 = Clock::now();
  contacts_->sum_forces(floes_, true);
  times_.contact_forces += seconds_since(t0);
}

void World::apply_effects() {
  if (effects_.empty()) return;
  // (the contacts' sum finds the covered floes; without contacts none is)
  if (!contacts_) covered_.assign(floes_.size(), 0);
  const std::vector<std::uint8_t>& covered = contacts_ ? contacts_->covered() : covered_;
  const double t = time_ + dt_.chosen;
  // buoyancy and drag both want the wave at each floe's x: one sine and cosine per floe, not
  // two (its time counts with the first effect, buoyancy)
  double sampling = 0.0;
  if (scene_.water) {
    const auto t0 = Clock::now();
    const std::size_t n = floes_.size();
    surface_.resize(n);
    const Vec3* position = floes_.position.data();  // in locals, as in predict_velocities
    Wave::Sample* surface = surface_.data();
    const Wave wave = wave_;
    PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, { surface[i] = wave.sample(position[i].x(), t); });
    sampling = seconds_since(t0);
  }
  const EffectContext ctx{t, dt_.chosen, &mass_, predict_all_ ? &predicted_velocity_ : nullptr,
                          predict_all_ ? &predicted_angular_velocity_ : nullptr, &covered,
                          scene_.water ? &surface_ : nullptr};
  for (std::size_t e = 0; e < effects_.size(); ++e) {
    const auto t0 = Clock::now();
    effects_[e]->apply(ctx, floes_);
    times_.effects[e].second += seconds_since(t0) + (e == buoyancy_index_ ? sampling : 0.0);
  }
}

double World::kinetic_energy() const {
  double e = 0.0;
  const bool isotropic = mass_.isotropic();
  for (std::size_t i = 0; i < floes_.size(); ++i) {
    if (floes_.fixed[i]) continue;
    const Vec3& w = floes_.angular_velocity[i];
    const double rotation = isotropic ? mass_.inertia.z() * w.squaredNorm() : [&] {
      const Vec3 w_body = floes_.orientation[i].conjugate() * w;
      return w_body.dot(mass_.inertia.cwiseProduct(w_body));
    }();
    e += 0.5 * mass_.translational_mass * floes_.velocity[i].squaredNorm() + 0.5 * rotation;
  }
  return e;
}

double World::potential_energy() const {
  double e = 0.0;
  for (const auto& eff : effects_) e += eff->potential_energy(floes_, mass_);
  return e;
}

namespace {
void require_settled(bool ahead, const char* what) {
  if (ahead)
    throw std::logic_error(std::string("World::") + what +
                           ": the velocities are half a kick ahead (the last step was not settled)");
}
}  // namespace

EnergyLedger World::ledger() const {
  require_settled(velocities_ahead_, "ledger");
  EnergyLedger l = ledger_;
  l.kinetic = kinetic_energy();
  return l;
}

void World::update_ledger(bool kicked) {
  const auto t0 = Clock::now();
  const double dt = dt_.chosen;
  ledger_.potential = potential_energy();
  ledger_.flowed += std::abs(ledger_.potential - previous_potential_);
  previous_potential_ = ledger_.potential;
  if (contacts_) {
    const ContactStepStats& s = contacts_->stats();
    ledger_.elastic = s.elastic_energy;
    // each force evaluation stands for the span [t - dt/2, t + dt/2] (as in the kicks)
    const ContactStage::DampingLoss damping =
        kicked ? contacts_->damping_loss(velocity_predictor(), dt) : contacts_->damping_loss(floes_, dt);
    ledger_.dissipated_normal += ledger_.damping_loss_ahead + damping.now;
    ledger_.damping_loss_ahead = damping.later;
    ledger_.dissipated_friction += s.friction_loss;
    ledger_.flowed += dt * s.abs_power;
  }
  // work of the effects accounted by work, at the velocities after the last kick
  for (const auto& e : effects_) {
    if (e->ledger_term() == LedgerTerm::potential) continue;
    const double p = e->power(floes_);
    (e->ledger_term() == LedgerTerm::buoyancy ? ledger_.work_buoyancy : ledger_.work_drag) += dt * p;
    ledger_.flowed += dt * std::abs(p);
  }
  times_.ledger += seconds_since(t0);
}

World::Snapshot World::save() const {
  require_settled(velocities_ahead_, "save");
  return {time_,
          steps_,
          next_id_,
          floes_,
          ledger(),
          contacts_ ? contacts_->history() : std::vector<ContactRecord>{},
          inflow_ ? inflow_->rng_state() : 0,
          next_inflow_};
}

void World::restore(const Snapshot& s) {
  time_ = s.time;
  steps_ = s.steps;
  next_id_ = s.next_id;
  floes_ = s.floes;
  velocities_ahead_ = false;  // a saved state is settled
  positions_finite_ = velocities_finite_ = false;
  ledger_ = s.ledger;
  previous_potential_ = ledger_.potential;
  // forces and torques of the saved step travel with the floes: nothing is recomputed, so a
  // resumed run continues bit for bit
  if (contacts_) {
    contacts_->set_history(s.contact_history);
    contacts_->floes_moved(std::numeric_limits<double>::infinity());  // anywhere
  }
  if (inflow_) {
    inflow_->set_rng_state(s.inflow_rng);
    next_inflow_ = s.next_inflow;
  }
}

}  // namespace pancake
