// Files written whole or not at all: a temporary name in the same folder, flushed, then
// renamed over the target, so a crash of the program (kill -9 included) never leaves a
// truncated file that looks complete. No fsync: that would guard against power loss too, at
// a cost per snapshot that runs with many snapshots do not want.
#pragma once

#include <filesystem>
#include <string_view>

namespace pancake {

// throws std::runtime_error naming the path and the OS reason
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

}  // namespace pancake
