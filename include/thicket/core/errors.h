// Errors for bad input at a boundary (file, configuration, command line). The CLI prints
// what() and exits 2. Expected outcomes of algorithms are values, not exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace thicket::core {

// Bad input a user can act on; the message names the file, line or key.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A configuration key that is unknown, of the wrong type, or breaks a rule.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace thicket::core
