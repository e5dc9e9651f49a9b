#include "study/problems.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/effects/buoyancy.hpp"
#include "core/effects/buoyancy_table4.hpp"
#include "core/placement.hpp"
#include "core/world.hpp"
#include "scene/scene_file.hpp"

namespace pancake::study {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double pi = std::numbers::pi;
// the paper's wave for the single floe and the evaluators' samples
constexpr double paper_wave_height = 3.5, paper_wave_length = 100.0;
// the steepest of the paper's waves (H = 5 m) bounds the four-variable table's inclinations
constexpr double steepest_wave_height = 5.0;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Scene bare_scene(double duration) {
  Scene s;
  s.path = "(study)";
  s.run.duration = duration;
  s.run.threads = 1;
  s.output.snapshot_interval = 0.0;
  s.output.checkpoint_interval = 0.0;
  return s;
}

FloePlacement floe_at(Vec3d position, Vec3d velocity = {0, 0, 0}, Vec3d normal = {0, 0, 1}) {
  FloePlacement p;
  p.position = position;
  p.velocity = velocity;
  p.normal = normal;
  return p;
}

// the scene's own contact period, or the paper pair's for a scene without contacts
double contact_period_of(const Scene& scene) {
  Scene s = scene;
  s.run.dt.reset();
  if (!s.contact) s.contact = ContactConfig{};
  const FloeShape shape = make_floe_shape(s.floes.diameter, s.floes.thickness, s.floes.density);
  return time_step_for(s, shape, mass_model_for(s, shape)).contact_period;
}

// every knob onto a scene
void apply_knobs(const Knobs& k, Scene& s) {
  s.run.rotation = k.rotation;
  if (s.water) {
    s.water->buoyancy = k.buoyancy;
    s.water->table_resolution = k.table_resolution;
  }
  if (s.contact) s.contact->face_angle = k.face_angle;
  s.run.dt = k.dt_fraction * contact_period_of(s);
}

// steps until the simulated time reaches t, timed
void run_until(World& w, double t, Cost& cost) {
  const auto t0 = Clock::now();
  while (w.time() < t - 0.5 * w.dt()) w.step();
  cost.wall_seconds += seconds_since(t0);
  cost.steps = w.steps();
}

}  // namespace

double paper_contact_period() {
  Scene s = bare_scene(1.0);
  s.contact = ContactConfig{};
  s.water = WaterConfig{};
  s.added_mass = AddedMassConfig{};
  return contact_period_of(s);
}

Trajectory run_single_floe(const Knobs& knobs, double duration) {
  // scenes/water/paper_wave_single.toml: on the surface at x = 10 m with the water's velocity
  // and the surface's slope
  Scene s = bare_scene(duration);
  s.domain.length = 200.0;
  s.domain.width = 8.75;
  s.floes.place.push_back(floe_at({10.0, 4.0, 1.3528}, {1.1115, 0.0, 0.8076}, {0.06463, 0.0, 1.0}));
  s.gravity = GravityConfig{};
  s.water = WaterConfig{};
  WavesConfig waves;
  waves.height = paper_wave_height;
  waves.length = paper_wave_length;
  s.waves = waves;
  s.drag = DragConfig{};
  s.added_mass = AddedMassConfig{};
  apply_knobs(knobs, s);

  World w(s);
  Trajectory traj;
  const int samples = static_cast<int>(std::lround(duration / single_floe_sample_interval));
  traj.centre.push_back(w.floes().position[0]);
  traj.axis.push_back(floe_axis(w.floes().orientation[0]));
  // the sample times fall between steps: interpolate linearly between the two steps around
  // each (an O(dt^2) error, below the integrator's; taking the nearest step would be O(dt))
  double t_before = 0.0;
  Vec3 c_before = traj.centre.back(), a_before = traj.axis.back();
  const auto t0 = Clock::now();
  for (int k = 1; k <= samples; ++k) {
    const double t = k * single_floe_sample_interval;
    while (w.time() < t - 1e-12) {
      t_before = w.time();
      c_before = w.floes().position[0];
      a_before = floe_axis(w.floes().orientation[0]);
      w.step();
    }
    const double u = w.time() > t_before ? (t - t_before) / (w.time() - t_before) : 1.0;
    traj.centre.push_back(c_before + u * (w.floes().position[0] - c_before));
    traj.axis.push_back(a_before + u * (floe_axis(w.floes().orientation[0]) - a_before));
  }
  traj.cost.wall_seconds = seconds_since(t0);
  traj.cost.steps = w.steps();
  return traj;
}

double trajectory_error(const Trajectory& a, const Trajectory& b, double diameter) {
  const double r = 0.5 * diameter;
  double worst = 0.0;
  const std::size_t n = std::min(a.centre.size(), b.centre.size());
  for (std::size_t k = 0; k < n; ++k)
    worst = std::max(worst, (a.centre[k] - b.centre[k]).norm() + r * (a.axis[k] - b.axis[k]).norm());
  return worst / diameter;
}

Collision run_collision(const Knobs& knobs, CollisionKind kind, double tilt_degrees) {
  Scene s = bare_scene(1.0);
  s.domain.length = 100.0;
  s.domain.width = 20.0;
  s.contact = ContactConfig{};
  const FloeShape shape = make_floe_shape(s.floes.diameter, s.floes.thickness, s.floes.density);
  constexpr double gap = 1e-3;  // m between the floes at the start
  Vec3 approach;
  if (kind == CollisionKind::rim) {
    s.floes.place.push_back(floe_at({50.0, 10.0, 0.0}, {0.5, 0.0, 0.0}));
    s.floes.place.push_back(floe_at({50.0 + shape.diameter() + gap, 10.0, 0.0}, {-0.5, 0.0, 0.0}));
    approach = Vec3::UnitX();
  } else {
    // the upper floe tilted about y: its low edge is r1 sin(tilt) below its centre
    const double tilt = tilt_degrees * pi / 180.0;
    const double z = shape.thickness() + shape.r1 * std::sin(tilt) + gap;
    s.floes.place.push_back(floe_at({50.0, 10.0, 0.0}, {0.0, 0.0, 0.5}));
    s.floes.place.push_back(
        floe_at({50.0, 10.0, z}, {0.0, 0.0, -0.5}, {std::sin(tilt), 0.0, std::cos(tilt)}));
    approach = Vec3::UnitZ();
  }
  apply_knobs(knobs, s);
  World w(s);
  const auto& f = w.floes();
  const double closing = (f.velocity[0] - f.velocity[1]).dot(approach);
  // until the contact has come and gone (or ten contact periods: a contact that never ends)
  const double limit = 10.0 * contact_period_of(s);
  bool touched = false;
  Collision c;
  const auto t0 = Clock::now();
  while (w.time() < limit) {
    w.step();
    const std::size_t n = w.contact_stats()->contacts;
    if (n > 0) touched = true;
    if (touched && n == 0) break;
  }
  c.cost.wall_seconds = seconds_since(t0);
  c.cost.steps = w.steps();
  c.restitution = (f.velocity[1] - f.velocity[0]).dot(approach) / closing;
  return c;
}

BarrierForce run_pile(const Knobs& knobs, double duration) {
  Scene s = bare_scene(duration);
  s.domain.length = 20.0;
  s.domain.width = 2.1;  // one floe across (the broad phase wants two diameters): its periodic image is 1.1 m off
  s.gravity = GravityConfig{};
  s.contact = ContactConfig{};
  s.water = WaterConfig{};
  s.drag = DragConfig{};
  s.added_mass = AddedMassConfig{};
  BarrierConfig barrier;
  barrier.position = 9.05;
  s.barrier = barrier;
  const FloeShape shape = make_floe_shape(s.floes.diameter, s.floes.thickness, s.floes.density);
  const double z0 = equilibrium_height(shape, s.water->density);
  constexpr double speed = 0.5;  // m/s toward the barrier
  // a row of four on the water, three rafted on it over the joints (slightly tilted, as rafted
  // floes lie, so that the face treatment matters)
  for (int i = 0; i < 4; ++i) s.floes.place.push_back(floe_at({5.5 + 1.002 * i, 1.05, z0}, {speed, 0.0, 0.0}));
  for (int i = 0; i < 3; ++i)
    s.floes.place.push_back(floe_at({6.0 + 1.002 * i, 1.05, z0 + shape.thickness() + 2e-3}, {speed, 0.0, 0.0},
                                    {0.02 * (i - 1), 0.01, 1.0}));
  apply_knobs(knobs, s);
  World w(s);
  BarrierForce out;
  const int bins = static_cast<int>(std::lround(duration / pile_bin));
  const auto t0 = Clock::now();
  for (int b = 0; b < bins; ++b) {
    double sum = 0.0;
    int n = 0;
    while (w.time() < (b + 1) * pile_bin - 0.5 * w.dt()) {
      w.step();
      sum += w.barrier_force();
      ++n;
    }
    out.bin_force.push_back(n > 0 ? sum / n : 0.0);
  }
  out.cost.wall_seconds = seconds_since(t0);
  out.cost.steps = w.steps();
  return out;
}

double force_error(const BarrierForce& a, const BarrierForce& reference) {
  double diff = 0.0, norm = 0.0;
  const std::size_t n = std::min(a.bin_force.size(), reference.bin_force.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double d = a.bin_force[k] - reference.bin_force[k];
    diff += d * d;
    norm += reference.bin_force[k] * reference.bin_force[k];
  }
  return norm > 0.0 ? std::sqrt(diff / norm) : std::sqrt(diff);
}

EnergyBalance run_short_paper(const Knobs& knobs, double duration, const std::filesystem::path& scene_file) {
  Scene s = load_scene(scene_file);
  s.run.duration = duration;
  s.run.threads = 1;
  apply_knobs(knobs, s);
  World w(s);
  EnergyBalance e;
  run_until(w, duration, e.cost);
  e.relative_error = std::abs(w.ledger().relative_error());
  e.floes = w.floes().size();
  return e;
}

namespace {

struct FloeSample {
  Vec3 centre;
  Quat orientation;
  double t;
};

std::vector<FloeSample> samples_of(const Trajectory& states) {
  std::vector<FloeSample> out;
  for (std::size_t k = 0; k < states.centre.size(); ++k)
    out.push_back({states.centre[k], Quat::FromTwoVectors(Vec3::UnitZ(), states.axis[k]),
                   k * single_floe_sample_interval});
  return out;
}

Wave paper_wave() {
  Wave wave;
  wave.height = paper_wave_height;
  wave.length = paper_wave_length;
  return wave;
}

const FloeShape& paper_shape() {
  static const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  return shape;
}

// largest error of eval against the exact tangent-plane force and moment, and its cost
template <class Eval>
EvaluatorError measure(const std::vector<FloeSample>& samples, Eval&& eval) {
  const FloeShape& shape = paper_shape();
  const WaterConfig water;
  const double g = 9.81;
  const Wave wave = paper_wave();
  const ExactBuoyancy exact(shape);
  const double force_scale = water.density * g * shape.volume;
  const double moment_scale = force_scale * shape.outer_radius();
  EvaluatorError e;
  for (const FloeSample& s : samples) {
    const ForceMoment a = eval(s, wave, water.density, g);
    const ForceMoment b = buoyancy_tangent_plane(exact, s.centre, s.orientation, wave, s.t, water.density, g);
    e.error = std::max({e.error, (a.force - b.force).norm() / force_scale, (a.moment - b.moment).norm() / moment_scale});
  }
  // cost: the whole sample set, repeated for at least 20 ms
  double sink = 0.0;
  int rounds = 0;
  const auto t0 = Clock::now();
  do {
    for (const FloeSample& s : samples) sink += eval(s, wave, water.density, g).force.z();
    ++rounds;
  } while (seconds_since(t0) < 0.02);
  e.seconds_per_call = seconds_since(t0) / (static_cast<double>(rounds) * samples.size());
  if (sink == 12345.678) e.error += 0.0;  // keeps the timed calls from being optimised away
  return e;
}

}  // namespace

EvaluatorError evaluator_error_table2(const Trajectory& states, std::array<int, 2> resolution, double) {
  const TableBuoyancy table(paper_shape(), resolution[0], resolution[1]);
  EvaluatorError e = measure(samples_of(states), [&](const FloeSample& s, const Wave& wave, double rho, double g) {
    return buoyancy_tangent_plane(table, s.centre, s.orientation, wave, s.t, rho, g);
  });
  e.nodes = static_cast<std::size_t>(resolution[0]) * resolution[1];
  return e;
}

EvaluatorError evaluator_error_table4(const Trajectory& states, std::array<int, 4> nodes, double) {
  const double max_inclination = std::atan(pi * steepest_wave_height / paper_wave_length);
  const Table4Buoyancy table(paper_shape(), nodes, max_inclination);
  EvaluatorError e = measure(samples_of(states), [&](const FloeSample& s, const Wave& wave, double rho, double g) {
    return table.evaluate(s.centre, s.orientation, wave, s.t, rho, g);
  });
  e.nodes = table.node_count();
  return e;
}

EvaluatorError evaluator_cost_exact(const Trajectory& states, double) {
  const ExactBuoyancy exact(paper_shape());
  return measure(samples_of(states), [&](const FloeSample& s, const Wave& wave, double rho, double g) {
    return buoyancy_tangent_plane(exact, s.centre, s.orientation, wave, s.t, rho, g);
  });
}

}  // namespace pancake::study
