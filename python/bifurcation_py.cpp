// bifurcation/ in Python: `poincare_map(**keys)`, a callable Poincare map with its Jacobian (the
// saltation chain of hybrid/variational.hpp), built by the same key mapping as the CLI's
// `bifurcation` (params/bifurcation_keys.hpp).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <mutex>

#include "bifurcation/poincare_map.hpp"
#include "params/bifurcation_keys.hpp"
#include "python/bindings.hpp"

namespace vibrocoat::python {
namespace {

namespace bif = vibrocoat::bifurcation;

const char* section_kind_name(bif::SectionKind k) {
  switch (k) {
    case bif::SectionKind::Strobe: return "strobe";
    case bif::SectionKind::Liftoff: return "liftoff";
    case bif::SectionKind::Impact: return "impact";
  }
  return "liftoff";
}

/// One map instance (maps hold solver state): calls are serialised by a mutex and run without
/// the GIL.
class PyPoincareMap {
 public:
  explicit PyPoincareMap(const params::ParamSet& p)
      : setup_(params::bifurcation_setup(p)), map_(setup_.factory()), keys_(params_dict(p)) {}

  bif::MapStep step(const bif::Vec& x, std::optional<double> lambda, bool jacobian,
                    bool records) const {
    if (x.size() != map_->dimension())
      throw py::value_error("poincare_map: x has " + std::to_string(x.size()) +
                            " components, the map's state has " + std::to_string(map_->dimension()));
    const double lam = lambda.value_or(params::base_value(setup_));
    bif::MapRequest req;
    req.jacobian = jacobian;
    req.records = records;
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    return map_->step(x, lam, req);
  }

  const params::BifurcationSetup& setup() const { return setup_; }
  const bif::PoincareMap& map() const { return *map_; }
  const py::dict& keys() const { return keys_; }

 private:
  params::BifurcationSetup setup_;
  std::unique_ptr<bif::PoincareMap> map_;
  py::dict keys_;
  mutable std::mutex mutex_;
};

py::dict step_dict(const bif::MapStep& s, bool jacobian, bool records) {
  py::dict d;
  d["x"] = s.x;
  if (jacobian) {
    d["jacobian"] = s.jacobian;
    d["dparam"] = s.dparam.size() ? py::object(py::cast(s.dparam)) : py::object(py::none());
  }
  d["signature"] = s.signature;
  d["drift"] = s.drift;
  d["cycles"] = s.cycles;
  if (records) {
    py::list rec;
    for (const auto& r : s.records) {
      py::dict e;
      e["kind"] = section_kind_name(r.kind);
      e["phase"] = r.phase;
      e["value"] = r.value;
      rec.append(e);
    }
    d["records"] = rec;
  }
  return d;
}

}  // namespace

void bind_bifurcation(py::module_& m) {
  py::class_<PyPoincareMap>(m, "PoincareMap",
                            "A Poincare map x' = P(x; lambda) of the single tablet (or its "
                            "flat-wall limit) with its Jacobian dP/dx from the saltation chain.")
      .def("__call__",
           [](const PyPoincareMap& self, const bif::Vec& x, std::optional<double> lambda) {
             return self.step(x, lambda, false, false).x;
           },
           py::arg("x"), py::arg("lam") = py::none(),
           "P(x; lam): one return; lam defaults to the varied parameter's value in the keys.")
      .def("jacobian",
           [](const PyPoincareMap& self, const bif::Vec& x, std::optional<double> lambda) {
             const bif::MapStep s = self.step(x, lambda, true, false);
             return py::make_tuple(s.x, s.jacobian);
           },
           py::arg("x"), py::arg("lam") = py::none(), "(P(x), dP/dx) at (x, lam).")
      .def("step",
           [](const PyPoincareMap& self, const bif::Vec& x, std::optional<double> lambda,
              bool jacobian, bool records) {
             return step_dict(self.step(x, lambda, jacobian, records), jacobian, records);
           },
           py::arg("x"), py::arg("lam") = py::none(), py::arg("jacobian") = false,
           py::arg("records") = false,
           "One return as a dict: x, [jacobian, dparam (None: not provided)], signature (the "
           "event sequence), drift (rad), cycles, [records: the section crossings].")
      .def_property_readonly("dimension", [](const PyPoincareMap& s) { return s.map().dimension(); })
      .def_property_readonly("angles",
                             [](const PyPoincareMap& s) {
                               std::vector<bool> a;
                               for (int i = 0; i < s.map().dimension(); ++i) a.push_back(s.map().is_angle(i));
                               return a;
                             },
                             "Which components are phases (rad, reduced to [0, 2 pi)).")
      .def_property_readonly("parameter", [](const PyPoincareMap& s) { return s.setup().param_name; })
      .def_property_readonly("lam", [](const PyPoincareMap& s) { return params::base_value(s.setup()); },
                             "The varied parameter's value in the keys (the default lam).")
      .def_property_readonly("section", [](const PyPoincareMap& s) { return s.setup().section; })
      .def_property_readonly("method", [](const PyPoincareMap& s) { return s.setup().method; })
      .def_property_readonly("keys", [](const PyPoincareMap& s) { return s.keys(); });
  m.def("poincare_map",
        [](py::kwargs kw) {
          return std::make_unique<PyPoincareMap>(
              keywords_to_params(params::poincare_map_schema(), kw));
        },
        "poincare_map(**keys): the Poincare map of `vibrocoat bifurcation` for the keys of "
        "parameters('poincare_map') (model, param, section, psi_star, strobe_phase and the "
        "tablet's).");
}

}  // namespace vibrocoat::python
