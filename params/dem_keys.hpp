/// The DEM's keys (INTERFACE.md's dem flags; scene keys and Python keywords alike), the spray's
/// spray_* keys among them, and the DemConfig and SprayConfig they build; shared by `dem`,
/// `crosscheck` and the Python package.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "coating/spray.hpp"
#include "dem_lite/config.hpp"
#include "params/param_set.hpp"

namespace vibrocoat::params {

std::vector<ParamSpec> dem_schema();
dem::DemConfig dem_config(const ParamSet& p);
/// The spray of `dem --spray` (validated against the drum by the observer that uses it).
coating::SprayConfig spray_config(const ParamSet& p);
/// Re-raises a library range error as an InputError at the source of the offending key, its
/// keys renamed by `renames` (DemConfig name -> the front end's, as crosscheck's dem_t_end).
[[noreturn]] void rethrow_config_error(const ParamSet& p, const dem::ConfigError& e,
                                       const std::map<std::string, std::string>& renames = {});

}  // namespace vibrocoat::params
