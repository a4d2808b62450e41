/// The keys of `bifurcation` (the single-tablet model's, then the map, the continuation, the PD
/// boundary and the confirmation runs; app/cmd_bifurcation.cpp's header says what each does).
#pragma once
#include <vector>

#include "params/param_set.hpp"

namespace vibrocoat::params {

std::vector<ParamSpec> bifurcation_schema();

}  // namespace vibrocoat::params
