// The simulated world and its step. One step reads as a table of contents:
// integrate positions, boundaries, find contacts, clear forces, contact forces, effects,
// integrate velocities, energy ledger.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/contacts.hpp"
#include "core/effects/effect.hpp"
#include "core/effects/inflow.hpp"
#include "core/floe_shape.hpp"
#include "core/integrate.hpp"
#include "core/ledger.hpp"
#include "core/scene.hpp"
#include "core/state.hpp"

namespace pancake {

// where the time of a run went, per stage and per effect (seconds of wall time)
struct StageTimes {
  double integrate = 0.0, boundaries = 0.0, find_contacts = 0.0, contact_forces = 0.0,
         ledger = 0.0;
  std::vector<std::pair<std::string, double>> effects;
};

// time step limits derived from the scene (SPEC §4)
struct TimeStepInfo {
  double contact_period = 0.0;  // s, duration of a head-on floe-floe collision
  double critical = 0.0;        // s, stability limit of the explicit scheme
  double chosen = 0.0;          // s, the step that will be used
  bool automatic = true;        // chosen from the contact period (no run.dt)
  const char* limited_by = "";  // what sets the stability limit, in words
};

// contact period, stability limit and the step a scene will run with; throws InputError for
// a run.dt past the limit
TimeStepInfo time_step_for(const Scene& scene, const FloeShape& shape, const MassModel& mass);
MassModel mass_model_for(const Scene& scene, const FloeShape& shape);

// fraction of the contact period used as the automatic step
inline constexpr double auto_dt_fraction = 1.0 / 50.0;
// |cos| of the angle between floe axes above which faces count as parallel, for
// contact.face_angle in degrees (0: never, 2.0 is returned)
// and the shape: at most the angle at which a face tilted across its diameter 2 r1 spans the
// thickness 2 r2 (sin = r2 / r1), beyond which a landing floe meets the other on its rim
double face_parallel_cos_for(double face_angle_degrees, const FloeShape& shape);

class World {
 public:
  explicit World(const Scene& scene);

  // One step. settle = false says that the caller steps again before it reads the floes'
  // velocities (or the ledger's kinetic energy, or saves): the step may then leave them half a
  // kick ahead, the next step's first half kick done in the same pass as its own second
  // (kick_twice; same numbers; for isotropic floes with no effect whose work is booked by its
  // power, which would read the velocities, as the ledger's damping loss does: it takes them
  // from the forces instead). Every other part of the state is the step's either way.
  void step(bool settle = true);
  // the floes' velocities are half a kick ahead of the step (the last step was not settled)
  bool velocities_ahead() const { return velocities_ahead_; }
  // takes velocities that are ahead back by half a kick, to round-off (v - h F / m): for a
  // run that stopped on a numerical failure, whose state is written for inspection
  void settle_velocities();
  // the last step's passes saw every position they wrote finite (the drift), or every
  // velocity and angular velocity (a kick_twice), and no floe came in since: the health check
  // need not read them again (false says only that it must look)
  bool positions_known_finite() const { return positions_finite_; }
  bool velocities_known_finite() const { return velocities_finite_; }
  // every floe's velocity predicted in one pass each step even where no effect needs it (where
  // one does, drag, it always is): the contacts then read it instead of predicting their
  // floes' own. The same bits either way; for tests, which compare the two
  void predict_every_floe() { predict_all_ = true; }
  // every candidate pair through the narrow phase each step (ContactStage::check_every_pair);
  // the same bits either way; for tests
  void check_every_pair() {
    if (contacts_) contacts_->check_every_pair();
  }
  const ContactStage* contact_stage() const { return contacts_.get(); }

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  double dt() const { return dt_.chosen; }
  const TimeStepInfo& time_step() const { return dt_; }
  const FloeArrays& floes() const { return floes_; }
  const FloeShape& shape() const { return shape_; }
  const MassModel& mass() const { return mass_; }
  // the ledger, with the kinetic energy of the current state: a state function the step does
  // not need, so it is summed over the floes when asked (at a series row, a check, a save)
  // instead of at every step
  EnergyLedger ledger() const;
  const Scene& scene() const { return scene_; }
  const StageTimes& stage_times() const { return times_; }
  // contacts of the last step (empty without [contact])
  const ContactStepStats* contact_stats() const { return contacts_ ? &contacts_->stats() : nullptr; }
  double barrier_force() const { return contacts_ ? contacts_->stats().barrier_force : 0.0; }

  // for checkpoints: everything the next step depends on
  struct Snapshot {
    double time;
    std::uint64_t steps;
    std::uint32_t next_id;
    FloeArrays floes;
    EnergyLedger ledger;
    std::vector<ContactRecord> contact_history;
    std::uint64_t inflow_rng = 0;  // the inflow's random stream, when the scene has [inflow]
    double next_inflow = 0.0;      // s, the inflow's next top-up
  };
  Snapshot save() const;
  void restore(const Snapshot& s);

  // The floes put in space order now (by cells across x, then y), their contact history with
  // them. A step does this itself every 1000 steps (at the steps whose count is a multiple of
  // it, so that a resumed run does it where the uninterrupted one did) once there are 1024
  // floes or more, where more than one slot in 4 holds a floe whose cell comes before the
  // last slot's. It changes no physics, only the order of the sums over the floes.
  void reorder_floes();

 private:
  void integrate_positions();
  void apply_boundaries();
  void predict_velocities();
  // half a kick with the last forces: the one prediction both the pass and the contacts use
  VelocityPredictor velocity_predictor() const { return {floes_, mass_, 0.5 * dt_.chosen}; }
  void clear_forces();
  // the contacts found and each one's forces evaluated from the floes' velocities, in one
  // pass of the threads
  void find_and_evaluate_contacts();
  void sum_contacts();  // into the floes, in contact order
  void apply_effects();
  void integrate_velocities();
  // the step's second half kick and the next step's first, in one pass (kick_twice)
  void integrate_velocities_on();
  // kicked: before the second half kick, whose velocities the damping loss then computes
  void update_ledger(bool kicked = false);
  void compute_forces();  // contacts found and evaluated, forces cleared, contact forces summed, effects

  double kinetic_energy() const;
  double potential_energy() const;

  Scene scene_;
  FloeShape shape_;
  MassModel mass_;
  TimeStepInfo dt_;
  FloeArrays floes_;
  std::uint32_t next_id_ = 0;
  std::unique_ptr<ContactStage> contacts_;
  std::unique_ptr<Inflow> inflow_;
  double next_inflow_ = 0.0;  // s, when the inflow zone is next topped up
  std::vector<std::unique_ptr<Effect>> effects_;
  EnergyLedger ledger_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  bool kicks_can_run_on_ = false;  // step(false) may kick twice in one pass (isotropic floes, no power terms)
  bool velocities_ahead_ = false;  // velocities_ahead()
  bool positions_finite_ = false, velocities_finite_ = false;  // *_known_finite()
  double previous_potential_ = 0.0;
  // velocities at the force evaluation, predicted from the half step with the last forces
  std::vector<Vec3> predicted_velocity_, predicted_angular_velocity_;
  bool predict_all_ = false;  // an effect needs every floe's predicted velocity (drag)
  std::vector<std::uint8_t> covered_;  // per floe, all 0: a world without contacts has none covered
  Wave wave_;                             // the water's wave (calm: height 0)
  std::vector<Wave::Sample> surface_;     // per floe: the wave at its x, for this step's effects
  std::size_t buoyancy_index_ = 0;        // in effects_: the one whose time includes surface_'s
  StageTimes times_;
  // each floe's cell code and slot into reorder_codes_; returns how many slots hold a floe
  // whose cell comes before the last slot's
  std::size_t space_codes();
  // the floes in the order of reorder_codes_, sorted
  void apply_space_order();
  // reorder_floes, where the floes have left enough of their space order
  void reorder_floes_if_disordered();
  // reorder_floes' numbers, kept so that it allocates nothing once they have grown
  std::vector<std::uint64_t> reorder_codes_;
  std::vector<std::uint32_t> reorder_order_;
  std::vector<std::uint8_t> reorder_scratch_;
};

}  // namespace pancake
