// run.json: what ran, how, and how it ended (CONTRACT.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/world.hpp"

namespace pancake {

// floes whose core disk reached past the barrier (core/contacts.hpp), over the whole run
struct BarrierOverrun {
  std::uint64_t floe_steps = 0;   // sum over steps of the floes past the wall
  double first_time = -1.0;       // s, when the first one did (-1: never)
  std::uint32_t first_floe = 0;
  double deepest = 0.0;           // m, the deepest reach of a core past the wall
  double deepest_time = 0.0;      // s
  std::uint32_t deepest_floe = 0;

  // adds one step's count; true when it is the run's first overrun
  bool add(std::size_t floes, double depth, std::uint32_t floe, double time);
};

struct RunInfo {
  std::string status = "running";  // running | completed | failed: reason
  double wall_seconds = 0.0;
  int threads = 1;                // the most the run may use
  bool threads_automatic = false;  // run.threads = 0: the count that steps fastest, tried now and then
  std::map<int, std::uint64_t> steps_by_threads;  // since this process started the run or resumed it
  std::uint64_t floe_steps = 0;   // sum over steps of the floes present
  BarrierOverrun overrun;         // written when the scene has a barrier
};

std::string run_json(const World& world, const RunInfo& info);
void write_run_json(const std::filesystem::path& run_dir, const World& world, const RunInfo& info);

// Reading back a run folder's run.json (as this program writes it): a top-level number (NaN
// when missing or unreadable) and the status ("" when missing)
double read_run_json_number(const std::filesystem::path& run_dir, const std::string& key);
std::string read_run_json_status(const std::filesystem::path& run_dir);

}  // namespace pancake
