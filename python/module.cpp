// The extension module vibrocoat._core: one binding room per library room (bindings.hpp).
#include "python/bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "vibrocoat: tablet motion in a vibratory coating pan (C++ core)";
  vibrocoat::python::bind_params(m);
  vibrocoat::python::bind_hybrid(m);
  vibrocoat::python::bind_bifurcation(m);
  vibrocoat::python::bind_dem(m);
  vibrocoat::python::bind_runs(m);
  vibrocoat::python::bind_sweep(m);
}
