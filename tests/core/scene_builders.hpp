// Small scenes built in code for the core tests (the paper's floe and contact by default).
#pragma once

#include "core/scene.hpp"
#include "core/world.hpp"

namespace pancake::testing {

inline Scene bare_scene(double duration = 1.0) {
  Scene s;
  s.path = "(test)";
  s.run.duration = duration;
  s.run.threads = 1;
  s.domain.length = 100.0;
  s.domain.width = 20.0;
  s.output.snapshot_interval = 0.0;
  s.output.checkpoint_interval = 0.0;
  return s;
}

inline Scene contact_scene(double restitution, double friction = 0.35, double duration = 1.0) {
  Scene s = bare_scene(duration);
  ContactConfig c;
  c.restitution = restitution;
  c.friction = friction;
  s.contact = c;
  return s;
}

inline FloePlacement floe_at(Vec3d position, Vec3d velocity = {0, 0, 0}, Vec3d normal = {0, 0, 1},
                             bool fixed = false, Vec3d angular_velocity = {0, 0, 0}) {
  FloePlacement p;
  p.position = position;
  p.velocity = velocity;
  p.normal = normal;
  p.fixed = fixed;
  p.angular_velocity = angular_velocity;
  return p;
}

// steps until the simulated time reaches t
inline void run_until(World& w, double t) {
  while (w.time() < t - 0.5 * w.dt()) w.step();
}

}  // namespace pancake::testing
