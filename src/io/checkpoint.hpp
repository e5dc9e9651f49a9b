// checkpoint/state.bin: everything a run needs to continue bit for bit, written atomically.
//
// Layout: the magic "PANCKPT\n" (8 bytes), the format version (u32), the payload's length
// (u64), the payload, then the SHA-256 of the payload (32 bytes). Numbers are little-endian
// host bytes (doubles as their IEEE bits), so a checkpoint is read back on the kind of machine
// that wrote it. A file that is truncated, altered or of another version is refused with an
// InputError that says which.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/world.hpp"
#include "io/run_info.hpp"

namespace pancake {

// 3: the ledger keeps the dashpot loss of the next half kick; 4: one tangential spring and
// 64 point bits per contact (the face manifold of fixed points); 5: the barrier overrun tally;
// 6: each floe's key and the next key (the floes in space order, FloeArrays); 7: each
// contact's closest direction, where its search starts at the next step. Versions 4 to 6
// are still read: the floes of 4 and 5 are in id order and their contacts keyed by ids, which
// are then the keys; a version 4 tally starts at zero where it resumes; a contact of 4 to 6
// searches its first step's closest points without a start (the same physics, not the same
// bits as a run that had not stopped)
inline constexpr std::uint32_t checkpoint_version = 7;

struct CheckpointState {
  // the scene it belongs to: a resumed run refuses another scene
  std::string scene_sha256;
  double dt = 0.0;

  World::Snapshot world{};

  // series.csv so far and the current interval's sums
  std::string series_text;
  double series_force_time = 0.0, series_interval_time = 0.0, series_peak_force = 0.0;
  // snapshots/index.csv and floes.pvd so far
  std::string snapshot_index;
  std::uint64_t snapshot_count = 0;
  std::string pvd_entries;
  std::uint64_t last_snapshot_step = 0;
  // profile.csv so far
  std::string profile_text;
  // when the next row, snapshot and checkpoint are due (s; +inf: never)
  double next_row = 0.0, next_snapshot = 0.0, next_checkpoint = 0.0;
  // run.json's floe-step count (wall time is not here: a checkpoint is a function of the run
  // alone, the same bytes for the same scene; run.json carries the wall time so far)
  std::uint64_t floe_steps = 0;
  // run.json's barrier overrun tally so far
  BarrierOverrun overrun{};
};

std::string encode_checkpoint(const CheckpointState& state);
// source names the file in messages; throws InputError for anything but a valid checkpoint
CheckpointState decode_checkpoint(std::string_view bytes, const std::string& source);

// run_dir/checkpoint/state.bin
std::filesystem::path checkpoint_file(const std::filesystem::path& run_dir);
void write_checkpoint(const std::filesystem::path& run_dir, const CheckpointState& state);
CheckpointState read_checkpoint(const std::filesystem::path& run_dir);

}  // namespace pancake
