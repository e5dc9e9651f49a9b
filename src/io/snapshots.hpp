// snapshots/: one CSV per snapshot (id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz) and index.csv
// (step,t,file) listing them; the same snapshot as VTK PolyData (snap_NNNNNN.vtp) and the
// run folder's floes.pvd listing the .vtp files with their times (ParaView time series).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/state.hpp"

namespace pancake {

class SnapshotWriter {
 public:
  explicit SnapshotWriter(std::filesystem::path run_dir);
  // writes the snapshot's .csv and .vtp, then index.csv and floes.pvd (all atomically)
  void write(std::uint64_t step, double t, const FloeArrays& floes);
  std::size_t count() const { return count_; }

  // index rows and .pvd entries so far, saved in checkpoints so a resumed run writes the
  // same index and collection
  const std::string& index_text() const { return index_; }
  const std::string& pvd_entries() const { return pvd_; }
  void restore(std::string index_text, std::size_t count, std::string pvd_entries) {
    index_ = std::move(index_text);
    count_ = count;
    pvd_ = std::move(pvd_entries);
  }

 private:
  std::filesystem::path run_dir_, dir_;
  std::string index_ = "step,t,file\n";
  std::string pvd_;  // <DataSet> lines of floes.pvd
  std::size_t count_ = 0;
};

// CSV text of one snapshot
std::string snapshot_csv(const FloeArrays& floes);

}  // namespace pancake
