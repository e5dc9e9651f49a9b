#include "io/run_folder.hpp"

#include <system_error>

#include "core/errors.hpp"

namespace pancake {

void prepare_run_folder(const std::filesystem::path& dir, FolderMode mode) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (exists && !fs::is_directory(dir, ec))
    throw InputError(dir.string() + ": exists and is not a folder");

  if (mode == FolderMode::resume) {
    if (!fs::exists(dir / "checkpoint" / "state.bin", ec))
      throw InputError(dir.string() + ": --resume needs a checkpoint, and this folder has none (checkpoint/state.bin)");
    return;
  }
  if (exists && !fs::is_empty(dir, ec)) {
    if (mode == FolderMode::fresh)
      throw InputError(dir.string() +
                       ": output folder is not empty; nothing was touched. Use --force to start over "
                       "(its contents are deleted) or --resume to continue from its checkpoint");
    for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the output folder: " + ec.message());
}

}  // namespace pancake
