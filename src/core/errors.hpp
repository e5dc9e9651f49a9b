// The two kinds of failure a user must be able to tell apart (CONTRACT.md exit codes).
#pragma once

#include <stdexcept>
#include <string>

namespace pancake {

// bad input: a scene, a command line or a file. Exit status 2, nothing written.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// a numerical failure detected during a run (NaN, interpenetration, energy from nowhere).
// Exit status 3; what was written before stays.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pancake
