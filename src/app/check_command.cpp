// pancake check: validate a scene and print what it switches on and the derived quantities.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/contact_law.hpp"
#include "core/world.hpp"
#include "scene/scene_file.hpp"

namespace pancake::app {

namespace {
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
      std::printf("  stability limit           %.6g s\n", dt.critical);
    }
    std::printf("\ntime step                   %.6g s (%s)\n", dt.chosen,
                dt.automatic ? (scene.contact ? "automatic: 1/50 of the contact period" : "automatic")
                             : "run.dt");
    std::printf("steps                       %.0f for %g s\n", std::ceil(scene.run.duration / dt.chosen - 0.5),
                scene.run.duration);
    return exit_ok;
  };
}

}  // namespace pancake::app
