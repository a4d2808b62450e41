/// The parameter schema (params/) on the command line: one CLI11 option per key, applied after
/// parsing so that a bad value is reported at its flag. The app speaks the schema's names
/// unqualified.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "params/input_error.hpp"
#include "params/param_set.hpp"

namespace CLI { class App; }

namespace vibrocoat::app {

using namespace vibrocoat::params;

/// Registers one string option per schema key on `cmd`; the strings land in `raw` and are
/// applied by apply_flags after parsing (so errors carry the flag name). Flags of kind Flag are
/// plain switches.
void add_schema_flags(CLI::App& cmd, const std::vector<ParamSpec>& schema,
                      std::map<std::string, std::string>& raw);
void apply_flags(ParamSet& params, const std::map<std::string, std::string>& raw);

}  // namespace vibrocoat::app
