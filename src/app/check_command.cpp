// pancake check: validate a scene and print what it switches on and the derived quantities.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/contact_law.hpp"
#include "core/effects/buoyancy.hpp"
#include "core/world.hpp"
#include "scene/scene_file.hpp"

namespace pancake::app {

namespace {

// seconds per call of f, over enough calls to take about 20 ms
template <class F>
double seconds_per_call(F&& f) {
  using Clock = std::chrono::steady_clock;
  int n = 1;
  for (;;) {
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) f(i);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (s > 0.02 || n > (1 << 24)) return s / n;
    n *= 4;
  }
}

// the buoyancy table against the exact evaluator over its whole domain (points between the
// nodes), and the cost of one evaluation of each evaluator
void print_buoyancy_report(const Scene& scene, const FloeShape& shape) {
  const auto& res = scene.water->table_resolution;
  const TableBuoyancy table(shape, res[0], res[1]);
  const ExactBuoyancy exact(shape);
  const double full = shape.volume, reach = shape.outer_radius();
  double worst_v = 0.0, worst_m = 0.0, at_h = 0.0, at_tilt = 0.0;
  const int n = 97;
  for (int j = 0; j < n; ++j) {
    const double tilt = (j + 0.5) / n * 0.5 * std::numbers::pi;
    const double e = shape.r1 * std::sin(tilt) + shape.r2;
    for (int i = 0; i < n; ++i) {
      const double h = -e + (i + 0.5) / n * 2.0 * e;
      const Submerged a = table.below_plane(h, tilt), b = exact.below_plane(h, tilt);
      const double dv = std::abs(a.volume - b.volume) / full;
      const double dm = std::hypot(a.volume * a.offset_t - b.volume * b.offset_t,
                                   a.volume * a.offset_n - b.volume * b.offset_n) / (full * reach);
      if (dv > worst_v) {
        worst_v = dv;
        at_h = h;
        at_tilt = tilt;
      }
      worst_m = std::max(worst_m, dm);
    }
  }
  std::printf("\nbuoyancy (%s; table %d x %d in centre distance and tilt)\n", to_string(scene.water->buoyancy),
              res[0], res[1]);
  std::printf("  table vs exact, worst     %.2e of the full floe's buoyancy (at h = %.4g m, tilt %.3g deg)\n",
              worst_v, at_h, at_tilt * 180.0 / std::numbers::pi);
  std::printf("                            %.2e of its moment (V R)\n", worst_m);
  volatile double sink = 0.0;
  // with the tilt's sine and cosine, as the simulation asks
  const double sin_tilt = std::sin(0.1), cos_tilt = std::cos(0.1);
  const double t_table =
      seconds_per_call([&](int i) { sink = sink + table.below_plane(0.01 * (i % 7), sin_tilt, cos_tilt).volume; });
  const double t_exact =
      seconds_per_call([&](int i) { sink = sink + exact.below_plane(0.01 * (i % 7), sin_tilt, cos_tilt).volume; });
  Wave wave;
  if (scene.waves) {
    wave.height = scene.waves->height;
    wave.length = scene.waves->length;
  }
  const Quat tilted(Eigen::AngleAxisd(0.1, Vec3::UnitY()));
  const double t_curved = seconds_per_call([&](int i) {
    sink = sink + buoyancy_curved_reference(shape, Vec3(1.0 * i, 0, -0.05), tilted, wave, 0.0,
                                            scene.water->density, 9.81).force.z();
  });
  std::printf("  one evaluation            table %.3g us, exact %.3g us, curved-surface reference %.3g us\n",
              1e6 * t_table, 1e6 * t_exact, 1e6 * t_curved);
}

struct CheckOptions {
  std::string scene;
  std::vector<std::string> overrides;
};
}  // namespace

CommandAction add_check_command(CLI::App& cli) {
  auto opt = std::make_shared<CheckOptions>();
  auto* sub = cli.add_subcommand("check", "Validate a scene; print the effects it switches on and the derived quantities (sizes, mass, contact period, time step)");
  sub->add_option("SCENE", opt->scene, "scene file (TOML)")->required();
  sub->add_option("--set", opt->overrides, "override a scene key, e.g. --set contact.restitution=0.5");
  return [opt] {
    const Scene scene = load_scene(opt->scene, opt->overrides);
    const FloeShape shape = make_floe_shape(scene.floes.diameter, scene.floes.thickness, scene.floes.density);
    const MassModel mass = mass_model_for(scene, shape);
    const TimeStepInfo dt = time_step_for(scene, shape, mass);

    std::printf("scene %s: valid\n", scene.path.c_str());
    std::printf("effects:");
    for (const auto& e : scene.effect_names()) std::printf(" %s", e.c_str());
    if (scene.effect_names().empty()) std::printf(" none (floes move freely)");
    std::printf("\n\nfloe (sphero-disk)\n");
    std::printf("  R1 (core disk radius)     %.6g m\n", shape.r1);
    std::printf("  R2 (half thickness)       %.6g m\n", shape.r2);
    std::printf("  volume                    %.6g m^3\n", shape.volume);
    std::printf("  mass                      %.6g kg\n", shape.mass);
    std::printf("  inertia Ixx, Iyy, Izz     %.6g, %.6g, %.6g kg m^2\n", shape.inertia.x(), shape.inertia.y(),
                shape.inertia.z());
    if (scene.added_mass)
      std::printf("  translational mass        %.6g kg (added mass C_m = %g)\n", mass.translational_mass,
                  scene.added_mass->coefficient);
    std::printf("  explicit floes            %zu\n", scene.floes.place.size());
    if (scene.floes.concentration)
      std::printf("  random layer              %.4g areal concentration\n", *scene.floes.concentration);
    if (scene.contact) {
      const double zeta = damping_ratio_for_restitution(scene.contact->restitution);
      std::printf("\ncontact\n");
      std::printf("  damping ratio             %.6g (calibrated for restitution %g without tension)\n", zeta,
                  scene.contact->restitution);
      std::printf("  contact period            %.6g s (head-on floe pair)\n", dt.contact_period);
    }
    if (dt.critical > 0.0) std::printf("\nstability limit             %.6g s (set by %s)\n", dt.critical, dt.limited_by);
    if (scene.water) print_buoyancy_report(scene, shape);
    std::printf("\ntime step                   %.6g s (%s)\n", dt.chosen,
                dt.automatic ? (scene.contact ? "automatic: 1/50 of the contact period" : "automatic")
                             : "run.dt");
    std::printf("steps                       %.0f for %g s\n", std::ceil(scene.run.duration / dt.chosen - 0.5),
                scene.run.duration);
    return exit_ok;
  };
}

}  // namespace pancake::app
