#include "io/run_info.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/atomic_file.hpp"
#include "io/json.hpp"

namespace pancake {

bool BarrierOverrun::add(std::size_t floes, double depth, std::uint32_t floe, double time) {
  if (floes == 0) return false;
  const bool first = floe_steps == 0;
  floe_steps += floes;
  if (first) {
    first_time = time;
    first_floe = floe;
  }
  if (depth > deepest) {
    deepest = depth;
    deepest_time = time;
    deepest_floe = floe;
  }
  return first;
}

std::string run_json(const World& world, const RunInfo& info) {
  const Scene& s = world.scene();
  const FloeShape& f = world.shape();
  JsonWriter j;
  j.begin_object();
  j.field("version", PANCAKE_VERSION);
  // absolute, so that `pancake render` finds the scene from any folder
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(s.path, ec);
  j.begin_object("scene").field("path", ec ? s.path : abs.lexically_normal().string()).field("sha256", s.sha256).field("overrides", s.overrides).end_object();
  j.field("seed", static_cast<unsigned long long>(s.run.seed));
  j.field("dt", world.dt());
  j.field("dt_automatic", world.time_step().automatic ? "yes" : "no");
  j.field("steps", static_cast<unsigned long long>(world.steps()));
  j.field("sim_time", world.time());
  j.field("duration", s.run.duration);
  j.field("wall_seconds", info.wall_seconds);
  j.field("floe_steps", static_cast<unsigned long long>(info.floe_steps));
  j.field("floe_steps_per_second",
          info.wall_seconds > 0.0 ? static_cast<double>(info.floe_steps) / info.wall_seconds : 0.0);
  j.field("threads", info.threads);
  j.field("threads_automatic", info.threads_automatic);
  j.begin_object("steps_by_threads");
  for (const auto& [threads, steps] : info.steps_by_threads)
    j.field(std::to_string(threads), static_cast<unsigned long long>(steps));
  j.end_object();
  j.field("rotation", to_string(s.run.rotation));
  j.field("effects", s.effect_names());
  j.field("floes", static_cast<unsigned long long>(world.floes().size()));
  j.begin_object("floe")
      .field("r1", f.r1)
      .field("r2", f.r2)
      .field("volume", f.volume)
      .field("mass", f.mass)
      .field("inertia", std::vector<double>{f.inertia.x(), f.inertia.y(), f.inertia.z()})
      .end_object();
  const TimeStepInfo& t = world.time_step();
  j.begin_object("time_step")
      .field("contact_period", t.contact_period)
      .field("stability_limit", t.critical)
      .end_object();
  const EnergyLedger& l = world.ledger();
  j.begin_object("energy")
      .field("kinetic", l.kinetic)
      .field("potential", l.potential)
      .field("elastic", l.elastic)
      .field("dissipated_normal", l.dissipated_normal)
      .field("dissipated_friction", l.dissipated_friction)
      .field("work_buoyancy", l.work_buoyancy)
      .field("work_drag", l.work_drag)
      .field("energy_error", l.relative_error())
      .end_object();
  if (s.barrier) {
    const BarrierOverrun& o = info.overrun;
    j.begin_object("barrier_overrun")
        .field("floe_steps", static_cast<unsigned long long>(o.floe_steps))
        .field("first_time", o.first_time)
        .field("first_floe", static_cast<unsigned long long>(o.first_floe))
        .field("deepest", o.deepest)
        .field("deepest_time", o.deepest_time)
        .field("deepest_floe", static_cast<unsigned long long>(o.deepest_floe))
        .end_object();
  }
  j.field("status", info.status);
  j.end_object();
  return j.str();
}

namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

double read_run_json_number(const std::filesystem::path& run_dir, const std::string& key) {
  const std::string text = read_text(run_dir / "run.json");
  const std::string quoted = "\"" + key + "\":";
  const std::size_t at = text.find(quoted);
  return at == std::string::npos ? NAN : std::strtod(text.c_str() + at + quoted.size(), nullptr);
}

std::string read_run_json_status(const std::filesystem::path& run_dir) {
  const std::string text = read_text(run_dir / "run.json");
  const std::string quoted = "\"status\": \"";
  const std::size_t at = text.find(quoted);
  if (at == std::string::npos) return "";
  const std::size_t end = text.find('"', at + quoted.size());
  return end == std::string::npos ? "" : text.substr(at + quoted.size(), end - at - quoted.size());
}

void write_run_json(const std::filesystem::path& run_dir, const World& world, const RunInfo& info) {
  write_file_atomic(run_dir / "run.json", run_json(world, info));
}

}  // namespace pancake
