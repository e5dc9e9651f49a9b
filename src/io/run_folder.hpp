// A run's output folder (CONTRACT.md): refused when not empty unless the user says --force
// (start over) or --resume (continue from its checkpoint).
#pragma once

#include <filesystem>

namespace pancake {

enum class FolderMode { fresh, force, resume };

// Makes `dir` ready for a run. fresh: it must not exist or be empty (InputError otherwise,
// and nothing is touched); force: its contents are removed; resume: it must hold a checkpoint.
void prepare_run_folder(const std::filesystem::path& dir, FolderMode mode);

}  // namespace pancake
