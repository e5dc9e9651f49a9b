#include <cstdio>

#include "app/commands.hpp"

namespace pancake::app {

int not_available_yet(const char* command, const char* what_is_missing) {
  std::fprintf(stderr,
               "pancake %s: not available yet: %s is not built in this version of pancake.\n"
               "Nothing was written.\n",
               command, what_is_missing);
  return exit_other;
}

}  // namespace pancake::app
