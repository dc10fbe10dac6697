#pragma once

// InputError, the one exception type for bad user input (exit 2 at the command line).

#include <stdexcept>
#include <string>

namespace warmstart {

// Bad user input (a file, a flag, a config value). The message names the source (file), the key
// and what was expected, e.g. "world.json: obstacles[2].radius: expected a number > 0, got -1".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace warmstart
