// The accuracy study's reference problems (SPEC §1, issue 7): small scenes built in code, each
// run with one setting of the model's knobs and reduced to the number the study compares.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/scene.hpp"
#include "core/vec.hpp"

namespace pancake::study {

// one setting of every knob the study turns
struct Knobs {
  double dt_fraction = 1.0 / 50.0;  // time step as a fraction of the scene's contact period
  BuoyancyMethod buoyancy = BuoyancyMethod::table;
  std::array<int, 2> table_resolution = WaterConfig{}.table_resolution;  // the default
  RotationScheme rotation = RotationScheme::walton_braun;
  double face_angle = 8.0;  // degrees (contact.face_angle)
};

// wall time of the stepping loop (World construction, tables included, left out: it is paid
// once per run, not per step) and the steps taken
struct Cost {
  double wall_seconds = 0.0;
  std::uint64_t steps = 0;
};

// head-on contact duration of the paper's floe pair (s): the unit of Knobs::dt_fraction for
// every problem, including those without contacts
double paper_contact_period();

// --- a single paper floe in the paper's wave (H = 3.5 m, L = 100 m), started on the surface
// with the water's velocity: gravity, buoyancy, waves, drag and added mass
struct Trajectory {
  std::vector<Vec3> centre, axis;  // sampled every sample_interval
  Cost cost;
};
inline constexpr double single_floe_sample_interval = 0.05;  // s
Trajectory run_single_floe(const Knobs& knobs, double duration);
// largest distance between the two trajectories' rim points, |delta centre| + R |delta axis|,
// over the floe's diameter
double trajectory_error(const Trajectory& a, const Trajectory& b, double diameter);

// --- two paper floes meeting head on, rim to rim (closing at 1 m/s) or face to face with the
// upper floe tilted (closing at 1 m/s along the vertical): the restitution the collision
// produces, from the centres' relative velocity along the line of approach
struct Collision {
  double restitution = 0.0;
  Cost cost;
};
enum class CollisionKind { rim, tilted_face };
Collision run_collision(const Knobs& knobs, CollisionKind kind, double tilt_degrees = 3.0);

// --- a small rafted pile (a row of four floes with three rafted on top) floating in calm water,
// driven at 0.5 m/s into the barrier and compressed against it by its own momentum and the
// water's drag: the barrier force averaged over bins
struct BarrierForce {
  std::vector<double> bin_force;  // N, mean over each bin
  Cost cost;
};
inline constexpr double pile_bin = 0.1;  // s
BarrierForce run_pile(const Knobs& knobs, double duration);
// root-mean-square difference of the binned forces over the reference's RMS
double force_error(const BarrierForce& a, const BarrierForce& reference);

// --- the paper's scene shortened (scenes/paper/short-H3.5.toml for `duration` s): the energy
// balance's error relative to the energy that has flowed, at the end
struct EnergyBalance {
  double relative_error = 0.0;
  std::size_t floes = 0;
  Cost cost;
};
EnergyBalance run_short_paper(const Knobs& knobs, double duration, const std::filesystem::path& scene_file);

// --- the buoyancy evaluators alone: force and moment on floe states sampled from a trajectory,
// against the exact evaluator, relative to the floe's full buoyancy (and its buoyancy times the
// outer radius for the moment); time per evaluation
struct EvaluatorError {
  double error = 0.0;             // largest relative force or moment error over the samples
  double seconds_per_call = 0.0;  // s
  std::size_t nodes = 0;          // table nodes (0: no table)
};
// table2: TableBuoyancy (resolution n_h x n_tilt); table4: the paper's four variables
EvaluatorError evaluator_error_table2(const Trajectory& states, std::array<int, 2> resolution, double t0);
EvaluatorError evaluator_error_table4(const Trajectory& states, std::array<int, 4> nodes, double t0);
EvaluatorError evaluator_cost_exact(const Trajectory& states, double t0);

}  // namespace pancake::study
