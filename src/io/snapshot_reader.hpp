// Reading a run's snapshots back (CONTRACT.md): snapshots/index.csv (step,t,file) and each
// snapshot CSV (id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz), columns found by header name. Also
// the scene path recorded in run.json. Every problem is a pancake::InputError naming the file
// and line.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pancake {

struct SnapshotEntry {
  std::uint64_t step = 0;
  double t = 0.0;
  std::filesystem::path file;  // absolute or relative to the working folder, ready to open
};

struct SnapshotFloe {
  std::int64_t id = 0;
  std::array<double, 3> position{};
  std::array<double, 4> orientation{1, 0, 0, 0};  // w, x, y, z; body -> world
  std::array<double, 3> velocity{};
  std::array<double, 3> angular_velocity{};      // world frame
};

// the rows of RUN/snapshots/index.csv, in file order
std::vector<SnapshotEntry> read_snapshot_index(const std::filesystem::path& run_dir);

// one snapshot file
std::vector<SnapshotFloe> read_snapshot(const std::filesystem::path& file);

// run.json's scene.path (as it was given to `pancake run`)
std::string read_run_scene_path(const std::filesystem::path& run_dir);
// run.json's scene.overrides: the --set KEY=VALUE the run was made with (empty for older runs)
std::vector<std::string> read_run_overrides(const std::filesystem::path& run_dir);

}  // namespace pancake
