// params/ in Python: keywords -> ParamSet, the schemas as data, and the error mapping
// (InputError -> ValueError naming key, value and allowed range; numerical failures ->
// RuntimeError saying what failed and when).
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>

#include "bifurcation/poincare_map.hpp"
#include "dem_lite/config.hpp"
#include "hybrid/hybrid_system.hpp"
#include "params/bifurcation_keys.hpp"
#include "params/crosscheck_keys.hpp"
#include "params/dem_keys.hpp"
#include "params/input_error.hpp"
#include "params/sweep_keys.hpp"
#include "params/tablet_keys.hpp"
#include "python/bindings.hpp"

namespace vibrocoat::python {
namespace {

using params::InputError;
using params::ParamKind;

std::string joined_list(const py::handle& seq) {
  std::string out;
  for (const auto& item : seq) out += (out.empty() ? "" : ",") + py::str(item).cast<std::string>();
  return out;
}

const char* kind_name(ParamKind k) {
  switch (k) {
    case ParamKind::Real: return "real";
    case ParamKind::RealOrInf: return "real or inf";
    case ParamKind::Integer: return "integer";
    case ParamKind::Choice: return "choice";
    case ParamKind::Flag: return "flag";
    case ParamKind::Text: return "text";
  }
  return "real";
}

std::vector<params::ParamSpec> schema_of(const std::string& command) {
  if (command == "trajectory") return params::tablet_schema();
  if (command == "bifurcation") return params::bifurcation_schema();
  if (command == "poincare_map") return params::poincare_map_schema();
  if (command == "dem") return params::dem_schema();
  if (command == "crosscheck") return params::crosscheck_schema();
  if (command == "sweep") return params::sweep_schema();
  throw py::value_error(fmt::format("parameters: unknown command '{}' (allowed: trajectory, "
                                    "poincare_map, bifurcation, dem, crosscheck, sweep)", command));
}

}  // namespace

params::ParamSet keywords_to_params(std::vector<params::ParamSpec> schema, const py::kwargs& kw) {
  params::ParamSet p(std::move(schema));
  apply_keywords(p, kw);
  return p;
}

params::ParamSet scene_and_keywords(std::vector<params::ParamSpec> schema, const std::string& scene,
                                    const py::dict& kw) {
  params::ParamSet p(std::move(schema));
  if (!scene.empty()) {
    if (!std::filesystem::exists(scene)) throw InputError(fmt::format("{}: scene file not found", scene));
    params::load_scene(p, scene);
  }
  apply_keywords(p, kw);
  return p;
}

void apply_keywords(params::ParamSet& p, const py::dict& kw) {
  for (const auto& [k, v] : kw) {
    std::string key = py::str(k).cast<std::string>();
    const std::string origin = "keyword " + key;
    auto find = [&p](const std::string& name) -> const params::ParamSpec* {
      for (const auto& s : p.schema())
        if (s.key == name) return &s;
      return nullptr;
    };
    const params::ParamSpec* spec = find(key);
    // A key that is a Python reserved word (from) is passed with a trailing underscore.
    if (!spec && key.size() > 1 && key.back() == '_' && (spec = find(key.substr(0, key.size() - 1))))
      key.pop_back();
    if (!spec)
      throw InputError(fmt::format("{}: unknown key '{}' (allowed: {})", origin, key, p.key_list()));
    PyObject* o = v.ptr();
    if (PyBool_Check(o)) p.set_value(key, v.cast<bool>(), origin);
    else if (PyLong_Check(o) || (PyIndex_Check(o) && !PyFloat_Check(o)))
      p.set_value(key, py::reinterpret_borrow<py::object>(v).cast<long>(), origin);
    else if (PyFloat_Check(o) || py::hasattr(v, "__float__"))
      p.set_value(key, py::reinterpret_borrow<py::object>(v).cast<double>(), origin);
    else if (PyUnicode_Check(o)) p.set_text(key, v.cast<std::string>(), origin);
    else if ((PyList_Check(o) || PyTuple_Check(o)) && spec->kind == ParamKind::Text)
      p.set_value(key, joined_list(v), origin);
    else
      throw InputError(fmt::format("{}: key '{}': a value of type {} is not allowed (allowed: {})",
                                   origin, key, py::str(v.get_type().attr("__name__")).cast<std::string>(),
                                   params::allowed_range(*spec)));
  }
}

py::dict params_dict(const params::ParamSet& p) {
  py::dict d;
  for (const auto& s : p.schema()) {
    if (!p.has(s.key)) continue;
    switch (s.kind) {
      case ParamKind::Real:
      case ParamKind::RealOrInf: d[s.key.c_str()] = p.real(s.key); break;
      case ParamKind::Integer: d[s.key.c_str()] = p.integer(s.key); break;
      case ParamKind::Flag: d[s.key.c_str()] = p.flag(s.key); break;
      default: d[s.key.c_str()] = p.text(s.key);
    }
  }
  return d;
}

void bind_params(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const InputError& x) {
      PyErr_SetString(PyExc_ValueError, x.what());
    } catch (const dem::ConfigError& x) {
      PyErr_SetString(PyExc_ValueError, x.what());
    } catch (const hybrid::NumericalError& x) {
      PyErr_SetString(PyExc_RuntimeError,
                      fmt::format("numerical failure at t = {:.17g} s: {}", x.time(), x.what()).c_str());
    } catch (const bifurcation::MapError& x) {
      PyErr_SetString(PyExc_RuntimeError, fmt::format("Poincare map failed: {}", x.what()).c_str());
    }
  });
  m.def("parameters",
        [](const std::string& command) {
          py::list out;
          for (const auto& s : schema_of(command)) {
            py::dict d;
            d["key"] = s.key;
            d["kind"] = kind_name(s.kind);
            d["default"] = s.default_text.empty() ? py::object(py::none()) : py::str(s.default_text);
            d["help"] = s.help;
            d["allowed"] = params::allowed_range(s);
            out.append(d);
          }
          return out;
        },
        py::arg("command"),
        "The keys of a command (trajectory, poincare_map, bifurcation, dem, crosscheck; sweep: the "
        "keys of a `sweep` scene): key, "
        "kind, default (as text), help and allowed range, from the same schema as the CLI's flags "
        "and scene files.");
}

}  // namespace vibrocoat::python
