#include "app/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/errors.hpp"
#include "core/world.hpp"
#include "io/run_info.hpp"
#include "io/series.hpp"
#include "io/snapshots.hpp"

namespace pancake::app {

namespace {

int effective_threads(const Scene& scene, int requested) {
  int n = requested >= 0 ? requested : scene.run.threads;
  if (n <= 0) n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return n;
}

bool state_is_finite(const FloeArrays& f) {
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!f.position[i].allFinite() || !f.velocity[i].allFinite() || !f.angular_velocity[i].allFinite())
      return false;
  return true;
}

void print_time_breakdown(const World& world, double wall) {
  const StageTimes& t = world.stage_times();
  std::printf("\nwhere the time went (%.3f s wall, %llu steps):\n", wall,
              static_cast<unsigned long long>(world.steps()));
  auto row = [wall](const char* name, double s) {
    std::printf("  %-16s %10.3f s  %5.1f%%\n", name, s, wall > 0 ? 100.0 * s / wall : 0.0);
  };
  double accounted = t.integrate + t.boundaries + t.find_contacts + t.contact_forces + t.ledger;
  row("find contacts", t.find_contacts);
  row("contact forces", t.contact_forces);
  for (const auto& [name, s] : t.effects) {
    row(name.c_str(), s);
    accounted += s;
  }
  row("integrate", t.integrate);
  row("boundaries", t.boundaries);
  row("ledger", t.ledger);
  row("output, other", std::max(0.0, wall - accounted));
}

}  // namespace

int run_scene(const Scene& scene, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  // everything that can be refused is checked before the folder is touched
  World world(scene);
  prepare_run_folder(options.out, options.mode);

  RunInfo info;
  info.threads = effective_threads(scene, options.threads);
#ifdef _OPENMP
  omp_set_num_threads(info.threads);
#endif
  write_run_json(options.out, world, info);

  SeriesRecorder series;
  SnapshotWriter snapshots(options.out);
  const std::filesystem::path series_file = options.out / "series.csv";
  const double dt = world.dt();
  const OutputConfig& out = scene.output;

  series.add_row(world);
  snapshots.write(world.steps(), world.time(), world.floes());
  std::uint64_t last_snapshot_step = world.steps();
  double next_row = out.series_interval;
  double next_snapshot = out.snapshot_interval > 0 ? out.snapshot_interval : INFINITY;
  auto last_flush = Clock::now();

  Progress progress(scene.run.duration, options.quiet);
  const auto start = Clock::now();
  int status = exit_ok;
  std::string failure;
  // half a step of slack so that round-off never adds or drops the last step
  while (world.time() < scene.run.duration - 0.5 * dt) {
    world.step();
    info.floe_steps += world.floes().size();
    series.add_step(world);
    if (world.time() >= next_row - 0.5 * dt) {
      series.add_row(world);
      next_row += out.series_interval;
      if (!state_is_finite(world.floes())) {
        failure = "non-finite state at step " + std::to_string(world.steps()) + ", t = " +
                  std::to_string(world.time()) + " s";
        status = exit_numerical;
        break;
      }
    }
    if (world.time() >= next_snapshot - 0.5 * dt) {
      snapshots.write(world.steps(), world.time(), world.floes());
      last_snapshot_step = world.steps();
      next_snapshot += out.snapshot_interval;
    }
    if (std::chrono::duration<double>(Clock::now() - last_flush).count() > 5.0) {
      series.write(series_file);
      last_flush = Clock::now();
    }
    progress.update(world.time(), world.floes().size());
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();

  // the final state is always written
  if (series.interval_time > 0.0) series.add_row(world);
  series.write(series_file);
  if (last_snapshot_step != world.steps()) snapshots.write(world.steps(), world.time(), world.floes());

  info.wall_seconds = wall;
  info.status = status == exit_ok ? "completed" : "failed: " + failure;
  write_run_json(options.out, world, info);
  progress.finish(world.time());
  if (status != exit_ok) {
    std::fprintf(stderr, "pancake run: numerical failure: %s; the final state is in %s\n", failure.c_str(),
                 (options.out / "snapshots").c_str());
    return status;
  }
  if (!options.quiet) {
    print_time_breakdown(world, wall);
    std::printf("%.3g floe-steps/s; energy balance error %.2e; output in %s\n",
                wall > 0 ? static_cast<double>(info.floe_steps) / wall : 0.0,
                world.ledger().relative_error(), options.out.c_str());
  }
  return exit_ok;
}

}  // namespace pancake::app
