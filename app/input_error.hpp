/// User-input errors of the vibrocoat CLI: every bad flag, scene key or value becomes an
/// InputError whose message names where it came from (file:line or flag), the key, the value and
/// the allowed range. main() turns it into exit status 2 (INTERFACE.md).
#pragma once
#include <stdexcept>
#include <string>

namespace vibrocoat::app {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vibrocoat::app
