// snapshots/: one CSV per snapshot (id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz) and index.csv
// (step,t,file) listing them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/state.hpp"

namespace pancake {

class SnapshotWriter {
 public:
  explicit SnapshotWriter(std::filesystem::path run_dir);
  // writes the snapshot file, then the index (both atomically)
  void write(std::uint64_t step, double t, const FloeArrays& floes);
  std::size_t count() const { return count_; }

  // index rows so far, saved in checkpoints so a resumed run writes the same index
  const std::string& index_text() const { return index_; }
  void restore(std::string index_text, std::size_t count) {
    index_ = std::move(index_text);
    count_ = count;
  }

 private:
  std::filesystem::path dir_;
  std::string index_ = "step,t,file\n";
  std::size_t count_ = 0;
};

// CSV text of one snapshot
std::string snapshot_csv(const FloeArrays& floes);

}  // namespace pancake
