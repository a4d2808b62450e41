/// The keys of the scene kinds that run the single tablet at several values of its keys:
/// `compare` (one run per value of `series`, the paths of Figs. 9-11 and 13 in one picture) and
/// `sweep` (the grid series x x_values: the article's Fig. 8, sweep/circulation_curves.hpp); and
/// their list keys' values.
#pragma once
#include <string>
#include <vector>

#include "params/param_set.hpp"

namespace vibrocoat::params {

/// The single-tablet keys that series_param and x_param may name.
const std::vector<std::string>& varied_keys();

/// The tablet's keys, series_param, series, no_plot.
std::vector<ParamSpec> compare_schema();
/// compare_schema(), x_param, x_values.
std::vector<ParamSpec> sweep_schema();

/// The values of list key `key` (a scene's array or "v1,v2,..."); throws InputError when the key
/// is unset or the list empty.
std::vector<std::string> list_values(const ParamSet& p, const std::string& key);

}  // namespace vibrocoat::params
