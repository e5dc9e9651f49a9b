// Runs a scene into a run folder: steps the world, writes the series, snapshots and run.json,
// shows progress, and prints where the time went.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "io/run_folder.hpp"

namespace pancake::app {

struct RunOptions {
  std::filesystem::path out;
  FolderMode mode = FolderMode::fresh;
  int threads = -1;  // -1: from the scene
  bool quiet = false;
};

// returns the exit status (0, or 3 for a numerical failure); throws InputError for bad input
int run_scene(const Scene& scene, const RunOptions& options);

}  // namespace pancake::app
