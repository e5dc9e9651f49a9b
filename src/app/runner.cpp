#include "app/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "app/thread_tuner.hpp"
#include "core/errors.hpp"
#include "core/health.hpp"
#include "core/world.hpp"
#include "io/checkpoint.hpp"
#include "io/profile.hpp"
#include "io/run_info.hpp"
#include "io/series.hpp"
#include "io/snapshots.hpp"
#include "render/run_recorder.hpp"

namespace pancake::app {

namespace {

// the thread count asked for: --threads, else run.threads; 0 (automatic) comes back as 0
int requested_threads(const Scene& scene, int requested) {
  return std::max(0, requested >= 0 ? requested : scene.run.threads);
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

// the first time a floe's core reaches past the barrier; the run goes on
std::string overrun_warning(const World& world, const ContactStepStats& c) {
  const Scene& s = world.scene();
  const double hold = s.contact->stiffness * world.shape().r2;
  char line[512];
  std::snprintf(line, sizeof line,
                "pancake run: warning: at step %llu, t = %.3f s, floe %u's core is %.3g m past the barrier: the ice "
                "pushes harder than the wall's contact spring holds over the rim (k_n r2 = %.3g kN for a floe flat "
                "against it). The wall still pushes back along -x, so the force on it stays right; the run goes on "
                "and counts these in run.json (barrier_overrun)",
                static_cast<unsigned long long>(world.steps()), world.time(), c.overrun_floe, c.barrier_overrun_depth,
                hold / 1e3);
  return line;
}

std::string overrun_summary(const World& world, const BarrierOverrun& o) {
  char line[384];
  std::snprintf(line, sizeof line,
                "pancake run: floes' cores were past the barrier in %llu floe-steps (the run has %llu steps); the "
                "deepest %.3g m (floe %u at t = %.3f s), the first at t = %.3f s (run.json: barrier_overrun)",
                static_cast<unsigned long long>(o.floe_steps), static_cast<unsigned long long>(world.steps()),
                o.deepest, o.deepest_floe, o.deepest_time, o.first_time);
  return line;
}

// wall_seconds of the run.json a killed run left (0 when it cannot be read): the wall time
// spent up to its last checkpoint, near enough
double previous_wall_seconds(const std::filesystem::path& run_dir) {
  const double w = read_run_json_number(run_dir, "wall_seconds");
  return std::isfinite(w) && w > 0.0 ? w : 0.0;
}

}  // namespace

int run_scene(const Scene& scene, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  // everything that can be refused is checked before the folder is touched
  World world(scene);
  // rendering during the run, when [render] asks for it (checked here too: size, camera, colour)
  std::unique_ptr<render::RunRecorder> recorder;
  if (render::RunRecorder::wanted(scene)) recorder = std::make_unique<render::RunRecorder>(scene, options.out);
  // what a checkpoint must have been made with: the scene file's bytes and the --set overrides
  std::string identity = scene.sha256;
  for (const std::string& o : scene.overrides) {
    identity += '\n';
    identity += o;
  }
  const bool resuming = options.mode == FolderMode::resume;
  std::optional<CheckpointState> checkpoint;
  if (resuming) {
    prepare_run_folder(options.out, options.mode);  // refuses a folder without a checkpoint
    checkpoint = read_checkpoint(options.out);
    if (checkpoint->scene_sha256 != identity)
      throw InputError("--resume: the scene " + scene.path + " is not the one " + options.out.string() +
                       " was run with (the file's sha256 or the --set overrides differ from the checkpoint's); "
                       "nothing was touched");
    if (checkpoint->dt != world.dt())
      throw InputError("--resume: the scene " + scene.path + " now runs with dt = " + std::to_string(world.dt()) +
                       " s, the checkpoint with " + std::to_string(checkpoint->dt) +
                       " s (a different --set?); nothing was touched");
    world.restore(checkpoint->world);
  } else {
    prepare_run_folder(options.out, options.mode);
  }

  RunInfo info;
  const int asked = requested_threads(scene, options.threads);
  info.threads_automatic = asked == 0;
#ifdef _OPENMP
  const int usable = usable_cpus();
#else
  const int usable = 1;  // built without OpenMP: automatic means one
#endif
  info.threads = info.threads_automatic ? usable : asked;
  // automatic: the tuner picks among the usable CPUs' count and its halves as the run goes
  ThreadTuner tuner(info.threads_automatic ? info.threads : 1);
  const int first_threads = info.threads_automatic ? tuner.threads() : info.threads;
  auto set_threads = [](int n) {
#ifdef _OPENMP
    omp_set_num_threads(n);
#else
    (void)n;
#endif
  };
  set_threads(first_threads);

  SeriesRecorder series;
  SnapshotWriter snapshots(options.out);
  ProfileRecorder profile(world.shape().volume, scene.domain.length, scene.domain.width);
  const std::filesystem::path series_file = options.out / "series.csv";
  const std::filesystem::path profile_file = options.out / "profile.csv";
  const double dt = world.dt();
  const OutputConfig& out = scene.output;

  double next_row = out.series_interval;
  double next_snapshot = out.snapshot_interval > 0 ? out.snapshot_interval : INFINITY;
  double next_checkpoint = out.checkpoint_interval > 0 ? out.checkpoint_interval : INFINITY;
  std::uint64_t last_snapshot_step = 0;
  double wall_before = 0.0;  // s of wall time spent before the checkpoint resumed from

  auto write_snapshot = [&] {
    snapshots.write(world.steps(), world.time(), world.floes());
    profile.add(world.time(), world.floes());
    profile.write(profile_file);
    if (recorder) recorder->add(world.time(), world.floes());
    last_snapshot_step = world.steps();
  };
  const auto start = Clock::now();
  auto save_checkpoint = [&] {
    CheckpointState s;
    s.scene_sha256 = identity;
    s.dt = dt;
    s.world = world.save();
    s.series_text = series.text();
    s.series_force_time = series.force_time;
    s.series_interval_time = series.interval_time;
    s.series_peak_force = series.peak_force;
    s.snapshot_index = snapshots.index_text();
    s.snapshot_count = snapshots.count();
    s.pvd_entries = snapshots.pvd_entries();
    s.last_snapshot_step = last_snapshot_step;
    s.profile_text = profile.text();
    s.next_row = next_row;
    s.next_snapshot = next_snapshot;
    s.next_checkpoint = next_checkpoint;
    s.floe_steps = info.floe_steps;
    s.overrun = info.overrun;
    // the series file and run.json (with the wall time so far, which a resumed run adds to)
    // first, so that what the folder shows is never behind its checkpoint
    series.write(series_file);
    info.wall_seconds = wall_before + std::chrono::duration<double>(Clock::now() - start).count();
    write_run_json(options.out, world, info);
    write_checkpoint(options.out, s);
  };

  if (checkpoint) {
    const CheckpointState& c = *checkpoint;
    series.set_text(c.series_text);
    series.force_time = c.series_force_time;
    series.interval_time = c.series_interval_time;
    series.peak_force = c.series_peak_force;
    snapshots.restore(c.snapshot_index, c.snapshot_count, c.pvd_entries);
    profile.set_text(c.profile_text);
    last_snapshot_step = c.last_snapshot_step;
    next_row = c.next_row;
    next_snapshot = c.next_snapshot;
    next_checkpoint = c.next_checkpoint;
    info.floe_steps = c.floe_steps;
    info.overrun = c.overrun;
    wall_before = previous_wall_seconds(options.out);
    info.wall_seconds = wall_before;
    checkpoint.reset();
    if (recorder) recorder->catch_up(world.time());
    if (!options.quiet)
      std::printf("resuming %s at t = %g s (step %llu)\n", options.out.c_str(), world.time(),
                  static_cast<unsigned long long>(world.steps()));
    write_run_json(options.out, world, info);
  } else {
    write_run_json(options.out, world, info);
    series.add_row(world);
    write_snapshot();
  }
  const std::uint64_t floe_steps_before = info.floe_steps;
  auto last_flush = Clock::now();

  Progress progress(scene.run.duration, options.quiet);
  int status = exit_ok;
  std::string failure;
  // half a step of slack so that round-off never adds or drops the last step
  while (world.time() < scene.run.duration - 0.5 * dt) {
    // a step after which the velocities are read (a series row, a snapshot, a checkpoint, the
    // last step) is settled; the others may leave them half a kick ahead (World::step), as
    // the tests below compare the same times the same way
    const double t_next = world.time() + dt;
    const bool settle = t_next >= next_row - 0.5 * dt || t_next >= next_snapshot - 0.5 * dt ||
                        t_next >= next_checkpoint - 0.5 * dt || !(t_next < scene.run.duration - 0.5 * dt);
    if (info.threads_automatic) {
      ++info.steps_by_threads[tuner.threads()];
      const auto t0 = Clock::now();
      world.step(settle);
      if (tuner.add_step(std::chrono::duration<double>(Clock::now() - t0).count(), world.floes().size()))
        set_threads(tuner.threads());
    } else {
      world.step(settle);
      ++info.steps_by_threads[info.threads];
    }
    info.floe_steps += world.floes().size();
    series.add_step(world);
    if (const ContactStepStats* c = world.contact_stats();
        c && info.overrun.add(c->barrier_overruns, c->barrier_overrun_depth, c->overrun_floe, world.time()))
      progress.message(overrun_warning(world, *c));
    const bool row_due = world.time() >= next_row - 0.5 * dt;
    if (row_due) {
      series.add_row(world);
      next_row += out.series_interval;
    }
    // a numerical failure stops the run; the state it reached is kept for inspection below
    if (const auto problem = check_health(world, row_due)) {
      failure = problem->describe();
      status = exit_numerical;
      world.settle_velocities();  // the state is written below
      break;
    }
    if (world.time() >= next_snapshot - 0.5 * dt) {
      write_snapshot();
      next_snapshot += out.snapshot_interval;
    }
    // last in the step: a resumed run starts with the next step, with everything above done
    if (world.time() >= next_checkpoint - 0.5 * dt) {
      next_checkpoint += out.checkpoint_interval;
      save_checkpoint();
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
  if (last_snapshot_step != world.steps()) write_snapshot();
  // and checkpointed, so that resuming a finished run rewrites the same files (a failed run's
  // checkpoint holds the state that failed, for inspection)
  if (out.checkpoint_interval > 0 || status != exit_ok) save_checkpoint();
  if (recorder) recorder->finish();

  info.wall_seconds = wall_before + wall;
  info.status = status == exit_ok ? "completed" : "failed: " + failure;
  write_run_json(options.out, world, info);
  progress.finish(world.time());
  if (status != exit_ok) {
    std::fprintf(stderr,
                 "pancake run: numerical failure: %s; the run stopped there: its state is the last snapshot in "
                 "%s and the checkpoint in %s, and everything written before stays\n",
                 failure.c_str(), (options.out / "snapshots").c_str(), (options.out / "checkpoint").c_str());
    return status;
  }
  if (info.overrun.floe_steps > 0) progress.message(overrun_summary(world, info.overrun));
  if (!options.quiet) {
    print_time_breakdown(world, wall);
    if (info.threads_automatic) {
      std::string counts;
      for (const auto& [threads, steps] : info.steps_by_threads)
        counts += (counts.empty() ? "" : ", ") + std::to_string(steps) + " steps on " + std::to_string(threads);
      std::printf("threads: automatic, up to %d: %s\n", info.threads, counts.c_str());
    }
    std::printf("%.3g floe-steps/s; energy balance error %.2e; output in %s\n",
                wall > 0 ? static_cast<double>(info.floe_steps - floe_steps_before) / wall : 0.0,
                world.ledger().relative_error(), options.out.c_str());
  }
  return exit_ok;
}

}  // namespace pancake::app
