// Energy ledger (SPEC §5): the state energies and the cumulative flows, so that
// kinetic + potential + elastic + dissipated - work done on the floes = initial energy,
// up to the discretisation error that energy_error reports.
#pragma once

namespace pancake {

struct EnergyLedger {
  // state, J, at the current time
  double kinetic = 0.0;    // translation (with added mass) and rotation
  double potential = 0.0;  // gravitational, true mass
  double elastic = 0.0;    // normal and tangential contact springs

  // cumulative, J, since the start
  double work_buoyancy = 0.0;        // done on the floes by buoyancy
  double work_drag = 0.0;            // done on the floes by water drag (<= 0 in still water)
  double work_boundary = 0.0;        // brought in by floes added, minus taken out by floes removed
  double dissipated_normal = 0.0;    // by the normal dashpot (>= 0)
  double dissipated_friction = 0.0;  // by Coulomb slip (>= 0)
  double flowed = 0.0;               // total energy that has moved between terms (the scale)

  double initial_total = 0.0;  // kinetic + potential + elastic at the start

  // J, what the dashpot forces of the last step take in the half kick that opens this one. A
  // force evaluated at the end of a step acts through the half kick that closes it and the one
  // that opens the next; its loss is booked with each half kick as it happens, else a
  // contact's first step would show a loss the kinetic energy has not yet seen (several % of a
  // damped collision's energy, taken back by its end; see ContactStage::damping_loss)
  double damping_loss_ahead = 0.0;

  double total() const { return kinetic + potential + elastic; }
  // balance error, absolute (J)
  double imbalance() const {
    return total() + dissipated_normal + dissipated_friction - work_buoyancy - work_drag -
           work_boundary - initial_total;
  }
  // balance error relative to the energy that has flowed (0 before anything moved)
  double relative_error() const;
};

}  // namespace pancake
