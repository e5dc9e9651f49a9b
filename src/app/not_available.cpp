#include <cstdio>

#include "app/commands.hpp"

namespace pancake::app {

int not_available_yet(const char* command, const char* what_is_missing) {
  std::fprintf(stderr,
               "pancake %s: not available yet: this version of pancake does not have %s.\n"
               "Nothing was written.\n",
               command, what_is_missing);
  return exit_other;
}

}  // namespace pancake::app
