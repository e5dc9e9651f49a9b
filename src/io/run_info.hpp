// run.json: what ran, how, and how it ended (CONTRACT.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/world.hpp"

namespace pancake {

struct RunInfo {
  std::string status = "running";  // running | completed | failed: reason
  double wall_seconds = 0.0;
  int threads = 1;
  std::uint64_t floe_steps = 0;   // sum over steps of the floes present
};

std::string run_json(const World& world, const RunInfo& info);
void write_run_json(const std::filesystem::path& run_dir, const World& world, const RunInfo& info);

}  // namespace pancake
