/// The DEM's parameters as a schema (INTERFACE.md's dem flags; scene keys alike) and the
/// DemConfig they build; shared by `vibrocoat dem` and `vibrocoat crosscheck`.
#pragma once
#include <vector>

#include "app/parameters.hpp"
#include "dem_lite/config.hpp"

namespace vibrocoat::app {

std::vector<ParamSpec> dem_schema();
dem::DemConfig dem_config(const ParamSet& p);
/// Re-raises a library range error as an InputError at the source of the offending key.
[[noreturn]] void rethrow_config_error(const ParamSet& p, const dem::ConfigError& e);

}  // namespace vibrocoat::app
