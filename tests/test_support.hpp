// Shared helpers for the test suites: temporary folders, scene files, running the binary.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pancake::testing {

// the OpenMP thread count for a scope, put back at its end (header-only, so that it is
// compiled with the test's own OpenMP flags). Built without OpenMP there is one thread:
// runs(n) says whether n threads can be had
class ScopedThreads {
 public:
  explicit ScopedThreads(int n) {
#ifdef _OPENMP
    omp_set_num_threads(n);
#else
    (void)n;
#endif
  }
  ~ScopedThreads() {
#ifdef _OPENMP
    omp_set_num_threads(before_);
#endif
  }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;
  static bool runs(int n) {
#ifdef _OPENMP
    return n >= 1;
#else
    return n == 1;
#endif
  }

 private:
#ifdef _OPENMP
  int before_ = omp_get_max_threads();
#endif
};

// a fresh, empty folder under the system temp dir, removed when the object dies
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "pancake-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// writes text to a file (creating parent folders) and returns its path
std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text);
std::string read_file(const std::filesystem::path& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// runs the pancake executable with the given arguments (a shell-quoted string)
CommandResult run_pancake(const std::string& args);

// runs an arbitrary shell command line
CommandResult run_command(const std::string& command_line);

// every path under dir, relative, sorted, with the bytes of each file ("<dir>" for folders)
std::vector<std::pair<std::string, std::string>> tree(const std::filesystem::path& dir);
// the cells of a CSV line (a trailing separator gives a last empty cell)
std::vector<std::string> split(const std::string& line, char sep = ',');

// path of a scene under tests/scenes/
std::string test_scene(const std::string& name);
// the path as one shell word
std::string shell_quote(const std::filesystem::path& p);
inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace pancake::testing
