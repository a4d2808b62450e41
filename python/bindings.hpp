/// What the Python package's rooms share: the keyword -> ParamSet conversion (the schema of
/// params/ is the one source of keys; a keyword's origin is "keyword KEY") and each room's
/// binding entry point (module.cpp calls them in order).
#pragma once
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "params/param_set.hpp"

namespace vibrocoat::python {

namespace py = pybind11;

/// A ParamSet of `schema` with every keyword of `kw` set at origin "keyword KEY": bool, int
/// (numpy integers too), float, str, or a list/tuple for a text key (joined by commas, as a
/// scene file's list). A key that is a Python reserved word is passed with a trailing underscore
/// (from_=1 for the key from). An unknown key or a bad value throws params::InputError (ValueError).
params::ParamSet keywords_to_params(std::vector<params::ParamSpec> schema, const py::kwargs& kw);
/// The same for keywords over keys already set (a scene file's): each keyword wins.
void apply_keywords(params::ParamSet& params, const py::dict& kw);
/// A ParamSet of `schema` from the scene file `scene` (none when empty) with the keywords over
/// it: defaults < scene < keywords. A missing or bad scene throws params::InputError.
params::ParamSet scene_and_keywords(std::vector<params::ParamSpec> schema, const std::string& scene,
                                    const py::dict& kw);

/// The resolved keys as a dict (key -> value), for results that record their parameters.
py::dict params_dict(const params::ParamSet& params);

void bind_params(py::module_& m);
void bind_hybrid(py::module_& m);
void bind_bifurcation(py::module_& m);
void bind_dem(py::module_& m);
void bind_runs(py::module_& m);
void bind_sweep(py::module_& m);

}  // namespace vibrocoat::python
