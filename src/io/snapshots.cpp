#include "io/snapshots.hpp"

#include <cstdio>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace pancake {

SnapshotWriter::SnapshotWriter(std::filesystem::path run_dir) : dir_(std::move(run_dir) / "snapshots") {
  std::filesystem::create_directories(dir_);
}

std::string snapshot_csv(const FloeArrays& floes) {
  std::string o = "id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n";
  o.reserve(o.size() + floes.size() * 200);
  for (std::size_t i = 0; i < floes.size(); ++i) {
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
  char name[32];
  std::snprintf(name, sizeof name, "snap_%06zu.csv", count_);
  write_file_atomic(dir_ / name, snapshot_csv(floes));
  index_ += std::to_string(step) + ",";
  append_number(index_, t);
  index_ += std::string(",") + name + "\n";
  write_file_atomic(dir_ / "index.csv", index_);
  ++count_;
}

}  // namespace pancake
