#include "io/snapshots.hpp"

#include <cstdio>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/vtk.hpp"

namespace pancake {

SnapshotWriter::SnapshotWriter(std::filesystem::path run_dir)
    : run_dir_(std::move(run_dir)), dir_(run_dir_ / "snapshots") {
  std::filesystem::create_directories(dir_);
}

std::string snapshot_csv(const FloeArrays& floes) {
  std::string o = "id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n";
  o.reserve(o.size() + floes.size() * 200);
  for (const std::uint32_t i : slots_by_id(floes)) {
    o += std::to_string(floes.id[i]);
    const Vec3& x = floes.position[i];
    const Quat& q = floes.orientation[i];
    const Vec3& v = floes.velocity[i];
    const Vec3& w = floes.angular_velocity[i];
    for (double value : {x.x(), x.y(), x.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z(), w.x(),
                         w.y(), w.z()}) {
      o += ',';
      append_number(o, value);
    }
    o += '\n';
  }
  return o;
}

void SnapshotWriter::write(std::uint64_t step, double t, const FloeArrays& floes) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "snap_%06zu", count_);
  const std::string csv_name = std::string(stem) + ".csv";
  const std::string vtp_name = std::string(stem) + ".vtp";
  write_file_atomic(dir_ / csv_name, snapshot_csv(floes));
  write_file_atomic(dir_ / vtp_name, snapshot_vtp(floes));
  index_ += std::to_string(step) + ",";
  append_number(index_, t);
  index_ += "," + csv_name + "\n";
  write_file_atomic(dir_ / "index.csv", index_);
  pvd_ += pvd_entry(t, "snapshots/" + vtp_name);
  write_file_atomic(run_dir_ / "floes.pvd", pvd_text(pvd_));
  ++count_;
}

}  // namespace pancake
