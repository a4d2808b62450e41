/// User-input errors: every bad flag, scene key or value becomes an InputError whose message names
/// where it came from (file:line, flag or keyword), the key, the value and the allowed range. The
/// CLI turns it into exit status 2 (INTERFACE.md), the Python package into ValueError.
#pragma once
#include <stdexcept>
#include <string>

namespace vibrocoat::params {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vibrocoat::params
