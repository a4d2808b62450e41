/// A ParamSet written back as a TOML scene file that load_scene reads to the same values (reals
/// in shortest round-trip form, always with a '.' or an exponent so that TOML keeps them reals).
#pragma once
#include <string>
#include <vector>

#include "params/param_set.hpp"

namespace vibrocoat::params {

/// `kind = "<kind>"`, a comment line, then every resolved key except `excluded`, in schema order.
std::string scene_toml(const ParamSet& params, const std::string& kind, const std::string& comment,
                       const std::vector<std::string>& excluded = {});

}  // namespace vibrocoat::params
