// Micro-benchmarks of the simulation core: broad phase, narrow phase per configuration,
// buoyancy evaluators, drag, the integration passes and a whole World::step on the shortened
// paper scene; with a run's checkpoint (PANCAKE_BENCH_RUN, PANCAKE_BENCH_SCENE), a step of its
// pile, and its narrow phase and neighbour-list rebuild alone.
// Run by hand, one thread for per-core figures:
//   OMP_NUM_THREADS=1 ./pancake_bench --benchmark_filter='^BM_[^F]' --benchmark_min_time=0.5
// (BM_Fig2Frame is render_bench.cpp's)
// items/s is pairs or floes or evaluations per second as each benchmark says.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/broad_phase.hpp"
#include "core/contacts.hpp"
#include "core/neighbour_list.hpp"
#include "core/effects/buoyancy.hpp"
#include "core/effects/drag.hpp"
#include "core/effects/waves.hpp"
#include "core/floe_shape.hpp"
#include "core/integrate.hpp"
#include "core/narrow_phase.hpp"
#include "core/parallel.hpp"
#include "core/placement.hpp"
#include "core/state.hpp"
#include "core/world.hpp"
#include "io/checkpoint.hpp"
#include "scene/scene_file.hpp"

namespace pancake {
namespace {

// the paper's floe (1 m x 167 mm, 900 kg/m^3)
FloeShape paper_floe() { return make_floe_shape(1.0, 0.167, 900.0); }

// a 50% random layer of about `floes` paper floes in a domain 8.75 m wide, floating on the wave
Scene layer_scene(double floes) {
  const double width = 8.75, disk = std::numbers::pi * 0.25;
  const double length = floes * disk / (0.5 * width);
  return parse_scene_text("[run]\nduration = 1.0\n[domain]\nlength = " + std::to_string(length) +
                              "\nwidth = 8.75\n[floes]\nconcentration = 0.5\n[gravity]\n[contact]\n"
                              "[water]\n[waves]\n[drag]\n[added_mass]\n",
                          "bench.toml");
}

// the layer compressed by 5% in x, so that neighbours come within reach as in a step with
// contacts (the random layer itself has none: its floes do not touch)
std::vector<Vec3> layer(double floes) {
  const Scene scene = layer_scene(floes);
  std::vector<Vec3> p = random_layer(scene, paper_floe(), {});
  for (Vec3& x : p) x.x() *= 0.95;
  return p;
}

// random sequential addition of a 50% layer (floes.concentration); items = floes placed
void BM_RandomLayer(benchmark::State& state) {
  const Scene scene = layer_scene(static_cast<double>(state.range(0)));
  const FloeShape shape = paper_floe();
  std::size_t placed = 0;
  for (auto _ : state) {
    const std::vector<Vec3> p = random_layer(scene, shape, {});
    placed += p.size();
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(placed));
}
BENCHMARK(BM_RandomLayer)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// broad phase: candidate pairs of a 50% random layer; items = floes
void BM_BroadPhase(benchmark::State& state) {
  const std::vector<Vec3> positions = layer(static_cast<double>(state.range(0)));
  const FloeShape shape = paper_floe();
  BroadPhase broad(2.0 * shape.outer_radius(), 8.75);
  std::vector<CandidatePair> pairs;
  broad.find_pairs(positions, pairs);  // warm: no allocation afterwards
  for (auto _ : state) {
    broad.find_pairs(positions, pairs);
    benchmark::DoNotOptimize(pairs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(positions.size()));
  state.SetLabel("floes=" + std::to_string(positions.size()) +
                 " pairs_per_floe=" + std::to_string(static_cast<double>(pairs.size()) / positions.size()));
}
BENCHMARK(BM_BroadPhase)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// neighbour list between rebuilds (what a step costs while no floe has moved half the skin):
// the layer jiggles by 5 mm, every call filters the list; items = floes
void BM_NeighbourList(benchmark::State& state) {
  const std::vector<Vec3> still = layer(static_cast<double>(state.range(0)));
  const FloeShape shape = paper_floe();
  const double reach = 2.0 * shape.outer_radius();
  NeighbourList list(reach, 8.75, 0.1 * reach);
  std::vector<std::uint32_t> ids(still.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::uint32_t>(i);
  std::vector<Vec3> moved = still;
  for (std::size_t i = 0; i < moved.size(); ++i) moved[i].x() += (i % 2 ? 0.005 : -0.005);
  std::vector<CandidatePair> pairs;
  list.find_pairs(still, ids, pairs);  // built once, warm
  bool flip = false;
  for (auto _ : state) {
    list.find_pairs(flip ? moved : still, ids, pairs);
    flip = !flip;
    benchmark::DoNotOptimize(pairs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(still.size()));
  state.SetLabel("floes=" + std::to_string(still.size()) + " rebuilds=" + std::to_string(list.rebuilds()));
}
BENCHMARK(BM_NeighbourList)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// narrow phase, one configuration per benchmark; items = contact evaluations
Vec3 tilted_axis(double degrees) {
  const double a = degrees * std::numbers::pi / 180.0;
  return {std::sin(a), 0.0, std::cos(a)};
}

void run_narrow(benchmark::State& state, const CoreDisk& a, const CoreDisk& b, double r2) {
  // a small wobble of b's position, so that nothing is hoisted out of the loop
  const double wobble[4] = {0.0, 1e-4, -1e-4, 2e-4};
  CoreDisk bb = b;
  int k = 0;
  std::int64_t touching = 0;
  for (auto _ : state) {
    bb.centre.x() = b.centre.x() + wobble[k++ & 3];
    const ContactGeometry g = floe_floe_contact(a, r2, bb, r2, face_parallel_cos_for(ContactConfig{}.face_angle, paper_floe()));
    touching += g.touching ? 1 : 0;
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(touching > 0 ? "touching" : "apart");
}

void BM_Narrow_RimRim(benchmark::State& state) {
  const FloeShape s = paper_floe();
  const CoreDisk a{{0, 0, 0}, {0, 0, 1}, s.r1};
  const CoreDisk b{{2.0 * s.outer_radius() - 0.01, 0.1, 0.0}, {0, 0, 1}, s.r1};
  run_narrow(state, a, b, s.r2);
}
BENCHMARK(BM_Narrow_RimRim);

void BM_Narrow_TiltedRimOnFace(benchmark::State& state) {
  const FloeShape s = paper_floe();
  const CoreDisk a{{0, 0, 0}, {0, 0, 1}, s.r1};
  // b tilted 30 degrees, its lowest rim point pressed 1 cm into a's top face
  const double tilt = 30.0 * std::numbers::pi / 180.0;
  // (its lowest rim point is at x = -0.2 + r1 cos 30 = 0.16, over a's face)
  const CoreDisk b{{-0.2, 0.05, 2.0 * s.r2 + s.r1 * std::sin(tilt) - 0.01}, tilted_axis(30.0), s.r1};
  run_narrow(state, a, b, s.r2);
}
BENCHMARK(BM_Narrow_TiltedRimOnFace);

void BM_Narrow_FaceOnFace(benchmark::State& state) {
  const FloeShape s = paper_floe();
  const CoreDisk a{{0, 0, 0}, {0, 0, 1}, s.r1};
  // b lying on a, 2 degrees from parallel, shifted by 0.3 m: the face manifold (whose points
  // are evaluated with the forces: BM_WorldStep_ShortH35)
  const CoreDisk b{{0.3, 0.1, 2.0 * s.r2 - 0.005}, tilted_axis(2.0), s.r1};
  run_narrow(state, a, b, s.r2);
}
BENCHMARK(BM_Narrow_FaceOnFace);

void BM_Narrow_FaceHandover(benchmark::State& state) {
  const FloeShape s = paper_floe();
  const CoreDisk a{{0, 0, 0}, {0, 0, 1}, s.r1};
  // 6 degrees: between 4 and 8, the manifold and the single point both
  const CoreDisk b{{-0.3, 0.1, 2.0 * s.r2 + s.r1 * std::sin(6.0 * std::numbers::pi / 180.0) - 0.01},
                   tilted_axis(6.0), s.r1};
  run_narrow(state, a, b, s.r2);
}
BENCHMARK(BM_Narrow_FaceHandover);

void BM_Narrow_Barrier(benchmark::State& state) {
  const FloeShape s = paper_floe();
  const double plane = 100.0;
  // a floe tilted 10 degrees with its rim 1 cm into the wall
  const CoreDisk a{{plane - s.r1 * std::cos(10.0 * std::numbers::pi / 180.0) - s.r2 + 0.01, 0.0, 0.0},
                   tilted_axis(10.0), s.r1};
  const double wobble[4] = {0.0, 1e-4, -1e-4, 2e-4};
  int k = 0;
  std::int64_t touching = 0;
  CoreDisk aa = a;
  for (auto _ : state) {
    aa.centre.x() = a.centre.x() + wobble[k++ & 3];
    const ContactGeometry g = floe_barrier_contact(aa, s.r2, plane, face_parallel_cos_for(ContactConfig{}.face_angle, paper_floe()));
    touching += g.touching ? 1 : 0;
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(touching > 0 ? "touching" : "apart");
}
BENCHMARK(BM_Narrow_Barrier);

// one contact's forces (the face manifold's springs are evaluated with the forces; the narrow
// phase, BM_Narrow_*, is done once outside the loop); items = contact evaluations
void run_pair(benchmark::State& state, const Vec3& xb, const Quat& qb) {
  const FloeShape s = paper_floe();
  ContactLaw law;
  law.stiffness_n = 167e3;
  law.stiffness_t = 0.6 * 167e3;
  law.friction = 0.35;
  law.damping_ratio = 0.4;
  const MassModel mass{s.mass, 1.15 * s.mass, s.inertia};
  FloeArrays f;
  f.push_back(0, {10, 5, 0}, Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
  f.push_back(1, xb, qb, {0.01, 0, 0}, Vec3::Zero(), false);
  ContactStage stage(law, s, mass, 8.75, std::nullopt, face_parallel_cos_for(ContactConfig{}.face_angle, s));
  const std::vector<Vec3> v(f.velocity), w(f.angular_velocity);
  stage.find_contacts(f);
  for (auto _ : state) {
    stage.apply_forces(f, v, w, 1e-3);
    benchmark::DoNotOptimize(f.force.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("contacts=" + std::to_string(stage.stats().contacts));
}

void BM_ContactPair_FaceOnFace(benchmark::State& state) {
  // b lying on a, 2 degrees from parallel, shifted by 0.3 m: the face manifold alone
  run_pair(state, {10.3, 5.1, 0.160}, Quat(Eigen::AngleAxisd(2.0 * std::numbers::pi / 180, Vec3::UnitY())));
}
BENCHMARK(BM_ContactPair_FaceOnFace);

void BM_ContactPair_RimOnFace(benchmark::State& state) {
  // b tilted 30 degrees with its rim on a's face: the single point alone
  const double tilt = 30.0 * std::numbers::pi / 180.0;
  run_pair(state, {9.8, 5.05, 0.167 + 0.4165 * std::sin(tilt) - 0.01}, Quat(Eigen::AngleAxisd(tilt, Vec3::UnitY())));
}
BENCHMARK(BM_ContactPair_RimOnFace);

// buoyancy: one below_plane evaluation over a spread of (h, tilt); items = evaluations
template <class Evaluator>
void run_buoyancy(benchmark::State& state, const Evaluator& ev) {
  const FloeShape s = paper_floe();
  constexpr int n = 64;
  std::vector<double> hs(n), sines(n), cosines(n);
  for (int i = 0; i < n; ++i) {
    const double tilt = 0.5 * std::numbers::pi * ((i * 37) % n) / n;
    sines[i] = std::sin(tilt);
    cosines[i] = std::cos(tilt);
    const double e = s.r1 * sines[i] + s.r2;
    hs[i] = e * (2.0 * ((i * 11) % n) / n - 1.0);
  }
  int k = 0;
  for (auto _ : state) {
    // the tilt by its sine and cosine, as the simulation passes it
    const Submerged sub = ev.below_plane(hs[k], sines[k], cosines[k]);
    benchmark::DoNotOptimize(sub);
    k = (k + 1) & (n - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Buoyancy_Table64(benchmark::State& state) {
  const TableBuoyancy table(paper_floe(), 64, 64);
  run_buoyancy(state, table);
}
BENCHMARK(BM_Buoyancy_Table64);

void BM_Buoyancy_Exact(benchmark::State& state) {
  const ExactBuoyancy exact(paper_floe());
  run_buoyancy(state, exact);
}
BENCHMARK(BM_Buoyancy_Exact)->Unit(benchmark::kMicrosecond);

// the whole tangent-plane buoyancy of one floe (surface sample, frame, table, force, moment)
void BM_Buoyancy_TangentPlanePerFloe(benchmark::State& state) {
  const FloeShape s = paper_floe();
  const TableBuoyancy table(s, 64, 64);
  Wave wave;
  wave.height = 3.5;
  const double h_eq = equilibrium_height(s, 1010.0);
  const Quat q(Eigen::AngleAxisd(0.1, Vec3(0.3, 1.0, 0.0).normalized()));
  double x = 0.0;
  for (auto _ : state) {
    x += 0.37;
    if (x > 100.0) x -= 100.0;
    const ForceMoment fm = buoyancy_tangent_plane(table, Vec3(x, 1.0, wave.elevation(x, 0.0) + h_eq), q, wave,
                                                  0.0, 1010.0, 9.81);
    benchmark::DoNotOptimize(fm);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Buoyancy_TangentPlanePerFloe);

// drag on a floating 50% layer; items = floes
void BM_Drag(benchmark::State& state) {
  const Scene scene = layer_scene(static_cast<double>(state.range(0)));
  const FloeShape s = paper_floe();
  const std::vector<Vec3> centres = random_layer(scene, s, {});
  FloeArrays floes;
  floes.reserve(centres.size());
  std::vector<Vec3> velocity, angular;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Vec3 v(0.1 * std::sin(0.1 * i), 0.05 * std::cos(0.3 * i), 0.02);
    const Vec3 w(0.01, -0.02, 0.05 * std::sin(0.2 * i));
    floes.push_back(static_cast<std::uint32_t>(i), centres[i], Quat::Identity(), v, w, false);
    velocity.push_back(v);
    angular.push_back(w);
  }
  const std::vector<std::uint8_t> covered(centres.size(), 0);
  Wave wave;
  wave.height = 3.5;
  Drag drag(*scene.drag, 1010.0, s, wave);
  const MassModel mass = mass_model_for(scene, s);
  EffectContext ctx;
  ctx.time = 0.0;
  ctx.dt = 1e-3;
  ctx.mass = &mass;
  ctx.velocity = &velocity;
  ctx.angular_velocity = &angular;
  ctx.covered = &covered;
  for (auto _ : state) {
    drag.apply(ctx, floes);
    benchmark::DoNotOptimize(floes.force.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(floes.size()));
}
BENCHMARK(BM_Drag)->Arg(10000)->Unit(benchmark::kMicrosecond);

// the three integration passes of a step (half kick, drift, half kick) over 4000 floes with
// spinning, tumbling state and fixed forces; range(0) 0: spheres (pancake's sphere limit, the
// LAMMPS comparison's floes), 1: paper floes (Walton-Braun); items = floe-steps
void BM_Integrate(benchmark::State& state) {
  const bool disks = state.range(0) == 1;
  const FloeShape s = disks ? paper_floe() : make_floe_shape(0.0, 0.167, 900.0);
  const MassModel mass{s.mass, s.mass, s.inertia};
  const std::size_t n = 4000;
  FloeArrays floes;
  floes.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.1 * static_cast<double>(i);
    const Quat q(Eigen::AngleAxisd(a, Vec3(std::sin(a), std::cos(a), 2.0).normalized()));
    floes.push_back(static_cast<std::uint32_t>(i), Vec3(0.2 * static_cast<double>(i), 1.0, 0.0), q,
                    Vec3(0.3 * std::sin(a), 0.2, 0.0), Vec3(2.0 * std::cos(a), 1.0, 3.0 * std::sin(a)), false);
    floes.force[i] = Vec3(1.0, -2.0, 0.5 * std::sin(a));
    floes.torque[i] = Vec3(0.01, 0.02 * std::cos(a), -0.01);
  }
  const double dt = 1.2e-4;
  for (auto _ : state) {
    kick(floes, mass, RotationScheme::walton_braun, 0.5 * dt);
    drift(floes, mass, RotationScheme::walton_braun, dt);
    kick(floes, mass, RotationScheme::walton_braun, 0.5 * dt);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.SetLabel(disks ? "paper floes" : "spheres");
}
BENCHMARK(BM_Integrate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Steps `world` once per iteration on range(0) threads; items = floe-steps
void step_world(benchmark::State& state, World& world, const std::string& label) {
#ifdef _OPENMP
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(static_cast<int>(state.range(0)));
#endif
  std::int64_t floe_steps = 0;
  const StageTimes before = world.stage_times();
  for (auto _ : state) {
    world.step();
    floe_steps += static_cast<std::int64_t>(world.floes().size());
  }
  state.SetItemsProcessed(floe_steps);
  // each stage's wall time, ms a step, in the label (counters would have to be in every
  // benchmark's row for the CSV output). The rest of a step is the state's health check and
  // the clock readings around the stages
  const StageTimes& after = world.stage_times();
  const double per_step = 1e3 / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  double effects = 0.0;
  for (std::size_t e = 0; e < after.effects.size(); ++e)
    effects += after.effects[e].second - (e < before.effects.size() ? before.effects[e].second : 0.0);
  char stages[200];
  std::snprintf(stages, sizeof stages, " ms a step: find %.3f forces %.3f effects %.3f integrate %.3f other %.3f",
                (after.find_contacts - before.find_contacts) * per_step,
                (after.contact_forces - before.contact_forces) * per_step, effects * per_step,
                (after.integrate - before.integrate) * per_step,
                (after.boundaries - before.boundaries + after.ledger - before.ledger) * per_step);
  state.SetLabel(label + "floes=" + std::to_string(world.floes().size()) + " threads=" + std::to_string(max_threads()) +
                 stages);
#ifdef _OPENMP
  omp_set_num_threads(threads_before);
#endif
}

// a whole step of the shortened paper scene (every effect on)
void BM_WorldStep_ShortH35(benchmark::State& state) {
  // the scene beside this source file (tests/bench/ -> the root), else from the working folder
  std::filesystem::path file =
      std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "scenes/paper/short-H3.5.toml";
  if (!std::filesystem::exists(file)) file = "scenes/paper/short-H3.5.toml";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError(("scene not found: " + file.string() + " (run from the source root)").c_str());
    return;
  }
  const Scene scene = load_scene(file);
  World world(scene);
  for (int i = 0; i < 20; ++i) world.step();  // past the first step's allocations
  step_world(state, world, "");
}
// one thread: items/s from the process's CPU time; two: from wall time (the CPU time counted
// is the main thread's only)
BENCHMARK(BM_WorldStep_ShortH35)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorldStep_ShortH35)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// The state PANCAKE_BENCH_RUN's checkpoint holds, stepped by PANCAKE_BENCH_SCENE's scene;
// null, and the benchmark skipped, when they are not set
std::unique_ptr<World> checkpoint_world(benchmark::State& state) {
  const char* run = std::getenv("PANCAKE_BENCH_RUN");
  const char* scene_file = std::getenv("PANCAKE_BENCH_SCENE");
  if (!run || !scene_file) {
    state.SkipWithError("set PANCAKE_BENCH_RUN (a run folder with a checkpoint) and PANCAKE_BENCH_SCENE (its scene)");
    return nullptr;
  }
  auto world = std::make_unique<World>(load_scene(scene_file));
  world->restore(read_checkpoint(run).world);
  // in space order, as a run's floes are between their reorders (a checkpoint of version 5 or
  // before has them in id order)
  world->reorder_floes();
  return world;
}

// A whole step of a run's state as its checkpoint holds it (a pile, which no fresh scene
// has): PANCAKE_BENCH_RUN names the run folder, PANCAKE_BENCH_SCENE its scene; skipped when
// they are not set. The state evolves over the iterations as a run's would.
void BM_WorldStep_Checkpoint(benchmark::State& state) {
  const std::unique_ptr<World> loaded = checkpoint_world(state);
  if (!loaded) return;
  World& world = *loaded;
  step_world(state, world, "t=" + std::to_string(world.time()) + " ");
}
BENCHMARK(BM_WorldStep_Checkpoint)->Arg(1)->Iterations(1500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorldStep_Checkpoint)->Arg(2)->Iterations(1500)->UseRealTime()->Unit(benchmark::kMillisecond);

// The narrow phase over every candidate pair of a checkpoint's state (PANCAKE_BENCH_RUN and
// PANCAKE_BENCH_SCENE as above): the pairs within reach, each with its own separation hint as
// the contact stage keeps them (filled by a first pass, outside the timing); items = pairs.
// Arg 1: each pair's closest-point search also starts from its closest direction, as the
// contact stage starts it from the last step's record; here the first pass's direction at this
// very state, so the best case of that start (a step moves it a little)
void BM_Narrow_Checkpoint(benchmark::State& state) {
  const bool warm = state.range(0) == 1;
  const std::unique_ptr<World> loaded = checkpoint_world(state);
  if (!loaded) return;
  World& world = *loaded;
  const Scene& scene = world.scene();
  const FloeArrays& f = world.floes();
  const FloeShape& s = world.shape();
  NeighbourList list(2.0 * s.outer_radius(), scene.domain.width, 0.0);
  std::vector<CandidatePair> pairs;
  list.find_pairs(f.position, f.id, pairs);
  const double parallel_cos = face_parallel_cos_for(scene.contact->face_angle, s);
  std::vector<Vec3> separation(pairs.size(), Vec3::Zero());
  std::vector<Vec3> closest(pairs.size(), Vec3::Zero());
  std::int64_t touching = 0;
  auto pass = [&](bool first) {
    touching = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const CandidatePair& p = pairs[k];
      const CoreDisk da{f.position[p.a], floe_axis(f.orientation[p.a]), s.r1};
      const CoreDisk db{shifted_in_y(f.position[p.b], p.shift_y), floe_axis(f.orientation[p.b]), s.r1};
      const ContactGeometry g =
          floe_floe_contact(da, s.r2, db, s.r2, parallel_cos, &separation[k], warm ? &closest[k] : nullptr);
      if (first) closest[k] = closest_direction(g);
      touching += g.touching ? 1 : 0;
      benchmark::DoNotOptimize(g);
    }
  };
  pass(true);
  for (auto _ : state) pass(false);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(pairs.size()));
  state.SetLabel(std::string(warm ? "started " : "") + "pairs=" + std::to_string(pairs.size()) +
                 " touching=" + std::to_string(touching));
}
BENCHMARK(BM_Narrow_Checkpoint)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The neighbour list's rebuild on a checkpoint's state (PANCAKE_BENCH_RUN and
// PANCAKE_BENCH_SCENE as above): the grid's pairs within reach and skin, as the contact stage
// lists them; items = floes
void BM_BroadPhase_Checkpoint(benchmark::State& state) {
  const std::unique_ptr<World> loaded = checkpoint_world(state);
  if (!loaded) return;
  World& world = *loaded;
  const Scene& scene = world.scene();
  const FloeArrays& f = world.floes();
  const double reach = 2.0 * world.shape().outer_radius();
  BroadPhase grid(1.1 * reach, scene.domain.width);  // the contact stage's skin: 0.1 of the reach
  std::vector<CandidatePair> pairs;
  for (auto _ : state) {
    grid.find_pairs(f.position, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(f.size()));
  state.SetLabel("floes=" + std::to_string(f.size()) + " pairs=" + std::to_string(pairs.size()));
}
BENCHMARK(BM_BroadPhase_Checkpoint)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pancake
