/// The keys of `crosscheck`: the single tablet's, the lists of (a/R, Fr) it runs, definition B's
/// map, and the DEM keys it shares (their specs taken from the DEM's schema, under crosscheck's
/// names where the single tablet owns the DEM's: dem_t_end, dem_dt).
#pragma once
#include <vector>

#include "params/param_set.hpp"

namespace vibrocoat::params {

std::vector<ParamSpec> crosscheck_schema();

}  // namespace vibrocoat::params
