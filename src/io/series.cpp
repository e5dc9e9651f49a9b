#include "io/series.hpp"

#include <algorithm>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace pancake {

const char* SeriesRecorder::header() {
  return "t,floes,barrier_force,kinetic,potential,elastic,work_buoyancy,work_drag,"
         "dissipated_normal,dissipated_friction,energy_error,barrier_force_peak,work_boundary,"
         "contacts,max_overlap";
}

void SeriesRecorder::add_step(const World& world) {
  const double f = world.barrier_force();
  force_time += f * world.dt();
  interval_time += world.dt();
  peak_force = std::max(peak_force, f);
}

void SeriesRecorder::add_row(const World& world) {
  const EnergyLedger& l = world.ledger();
  const ContactStepStats* c = world.contact_stats();
  const double mean_force = interval_time > 0.0 ? force_time / interval_time : world.barrier_force();
  std::string& o = text_;
  auto num = [&o](double v) {
    append_number(o, v);
    o += ',';
  };
  num(world.time());
  o += std::to_string(world.floes().size()) + ",";
  num(mean_force);
  num(l.kinetic);
  num(l.potential);
  num(l.elastic);
  num(l.work_buoyancy);
  num(l.work_drag);
  num(l.dissipated_normal);
  num(l.dissipated_friction);
  num(l.relative_error());
  num(interval_time > 0.0 ? peak_force : world.barrier_force());
  num(l.work_boundary);
  o += std::to_string(c ? c->contacts : 0) + ",";
  append_number(o, c ? c->max_overlap : 0.0);
  o += '\n';
  force_time = interval_time = peak_force = 0.0;
}

void SeriesRecorder::write(const std::filesystem::path& file) const { write_file_atomic(file, text_); }

}  // namespace pancake
