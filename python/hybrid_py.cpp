// hybrid/ in Python: `HybridSystem` built from Python callables (modes, vector fields, guards
// with a crossing direction, resets) and run by the library's event layer on CVODE
// (hybrid::Simulator + hybrid::CvodeBackend). The run holds no GIL; each callback takes it back,
// checks for Ctrl-C (PyErr_CheckSignals: KeyboardInterrupt ends the run) and calls Python.
//
// What a Python model does not supply (hybrid/hybrid_system.hpp): no spans or monotone
// stretches (guard_values_rates_spans), so the event layer samples each guard at the mode's
// sample step (max_step) and certifies no first root beyond what the samples (and the rates,
// where every guard of the mode has one) show; no closed-form flow; Jacobians by differences.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "hybrid/cvode/cvode_backend.hpp"
#include "hybrid/event_log.hpp"
#include "hybrid/simulator.hpp"
#include "python/bindings.hpp"

namespace vibrocoat::python {
namespace {

using hybrid::Crossing;
using hybrid::Vec;

struct PyGuard {
  std::string name;
  py::object value, reset, rate;  // reset, rate: None allowed
  Crossing direction = Crossing::Falling;
  double scale = 0;
};

struct PyMode {
  std::string name;
  int dimension = 0;
  py::object field;  // None for dimension 0
  std::vector<PyGuard> guards;
  double max_step = std::numeric_limits<double>::infinity();
};

Crossing crossing_of(const std::string& d) {
  if (d == "falling") return Crossing::Falling;
  if (d == "rising") return Crossing::Rising;
  if (d == "either") return Crossing::Either;
  throw py::value_error("Guard: direction '" + d + "' (allowed: falling, rising, either)");
}

py::array_t<double> array_of(const double* x, py::ssize_t n) { return py::array_t<double>(n, x); }

/// Ctrl-C while a callback holds the GIL: KeyboardInterrupt propagates out of the run.
void check_signals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

class PyHybridSystem final : public hybrid::HybridSystem {
 public:
  PyHybridSystem(std::vector<PyMode> modes, double period) : modes_(std::move(modes)), period_(period) {
    if (modes_.empty()) throw py::value_error("HybridSystem: no modes");
    if (!(period_ >= 0) || !std::isfinite(period_))
      throw py::value_error(fmt::format("HybridSystem: period {} (allowed: 0 <= T < inf)", period_));
    for (int i = 0; i < static_cast<int>(modes_.size()); ++i) {
      const PyMode& md = modes_[i];
      if (index_.count(md.name)) throw py::value_error("HybridSystem: mode '" + md.name + "' given twice");
      index_[md.name] = i;
      if (md.dimension < 0 || md.dimension > hybrid::kRecordCapacity)
        throw py::value_error(fmt::format("Mode '{}': dimension {} (allowed: 0 <= n <= {}, the event "
                                          "log's inline capacity)", md.name, md.dimension,
                                          hybrid::kRecordCapacity));
      if (md.dimension > 0 && md.field.is_none())
        throw py::value_error("Mode '" + md.name + "': dimension > 0 needs a field(t, x, p)");
      std::vector<hybrid::GuardSpec> specs;
      bool rates = !md.guards.empty();
      for (int k = 0; k < static_cast<int>(md.guards.size()); ++k) {
        const PyGuard& g = md.guards[k];
        specs.push_back({g.name, g.direction, g.scale, k});
        rates = rates && !g.rate.is_none();
      }
      specs_.push_back(std::move(specs));
      rates_.push_back(rates);
    }
  }

  int mode_index(const py::handle& m) const {
    if (py::isinstance<py::str>(m)) {
      const auto it = index_.find(m.cast<std::string>());
      if (it == index_.end())
        throw py::value_error("HybridSystem: no mode named '" + m.cast<std::string>() + "'");
      return it->second;
    }
    const int i = m.cast<int>();
    if (i < 0 || i >= mode_count()) throw py::value_error(fmt::format("HybridSystem: no mode {}", i));
    return i;
  }

  int mode_count() const override { return static_cast<int>(modes_.size()); }
  std::string mode_name(int mode) const override { return modes_[mode].name; }
  int dimension(int mode) const override { return modes_[mode].dimension; }
  double period() const override { return period_; }
  double max_step(int mode) const override { return modes_[mode].max_step; }

  void vector_field(int mode, double t, const double* x, const Vec& p, double* dxdt) const override {
    const PyMode& md = modes_[mode];
    py::gil_scoped_acquire gil;
    check_signals();
    ++callbacks_;
    const py::object r = md.field(t, array_of(x, md.dimension), array_of(p.data(), p.size()));
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
    if (!a || a.ndim() != 1 || a.shape(0) != md.dimension)
      throw py::value_error(fmt::format("Mode '{}': field(t, x, p) must return {} numbers",
                                        md.name, md.dimension));
    std::copy(a.data(), a.data() + md.dimension, dxdt);
  }

  const std::vector<hybrid::GuardSpec>& guards(int mode, const Vec&) const override {
    return specs_[mode];
  }

  void guard_values(int mode, double t, const double* x, const Vec& p, double* g) const override {
    evaluate(mode, t, x, p, g, nullptr);
  }
  bool has_guard_rates(int mode) const override { return rates_[mode]; }
  void guard_rates(int mode, double t, const double* x, const Vec& p, double* dg) const override {
    evaluate(mode, t, x, p, nullptr, dg);
  }
  void guard_values_and_rates(int mode, double t, const double* x, const Vec& p, double* g,
                              double* dg) const override {
    evaluate(mode, t, x, p, g, dg);
  }

  hybrid::Transition reset(int mode, int guard, double t, const Vec& x, const Vec& p) const override {
    const PyGuard& g = modes_[mode].guards[guard];
    py::gil_scoped_acquire gil;
    check_signals();
    ++callbacks_;
    hybrid::Transition tr;
    tr.mode = mode;
    tr.x = x;
    tr.p = p;
    const py::object r = g.reset.is_none() ? py::object(py::none())
                                           : g.reset(t, array_of(x.data(), x.size()),
                                                     array_of(p.data(), p.size()));
    if (r.is_none()) {
      tr.stop = true;  // a terminal event
    } else {
      const auto tup = r.cast<py::tuple>();
      if (tup.size() != 2 && tup.size() != 3)
        throw py::value_error("Guard '" + g.name + "': reset must return None, (mode, x) or (mode, x, p)");
      tr.mode = mode_index(tup[0]);
      tr.x = tup[1].cast<Vec>();
      tr.p = tup.size() == 3 ? tup[2].cast<Vec>() : p;
      if (tr.x.size() != dimension(tr.mode))
        throw py::value_error(fmt::format("Guard '{}': reset gives {} states for mode '{}' of "
                                          "dimension {}", g.name, tr.x.size(), mode_name(tr.mode),
                                          dimension(tr.mode)));
    }
    tr.events.push_back({g.name, tr.mode, false, guard});
    return tr;
  }

  long callbacks() const { return callbacks_.load(); }

 private:
  void evaluate(int mode, double t, const double* x, const Vec& p, double* g, double* dg) const {
    const PyMode& md = modes_[mode];
    py::gil_scoped_acquire gil;
    check_signals();
    const py::array_t<double> xa = array_of(x, md.dimension), pa = array_of(p.data(), p.size());
    for (size_t k = 0; k < md.guards.size(); ++k) {
      if (g) {
        ++callbacks_;
        g[k] = md.guards[k].value(t, xa, pa).cast<double>();
      }
      if (dg) {
        ++callbacks_;
        dg[k] = md.guards[k].rate(t, xa, pa).cast<double>();
      }
    }
  }

  std::vector<PyMode> modes_;
  double period_;
  std::map<std::string, int> index_;
  std::vector<std::vector<hybrid::GuardSpec>> specs_;
  std::vector<bool> rates_;
  mutable std::atomic<long> callbacks_{0};
};

/// Rows of (possibly empty) state vectors as one (rows, width) array, NaN-padded.
template <class Get>
py::array_t<double> padded(size_t rows, int width, Get get) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(width)});
  auto m = a.mutable_unchecked<2>();
  for (size_t i = 0; i < rows; ++i) {
    const auto& v = get(i);
    for (int j = 0; j < width; ++j) m(i, j) = j < v.size() ? v[j] : std::nan("");
  }
  return a;
}

py::dict run_system(PyHybridSystem& sys, const py::handle& mode, const Vec& x0, double t_end,
                    const std::optional<Vec>& p0_given, double t0, double rtol, double atol, const std::string& method,
                    double sample_dt, int zeno_events, double zeno_window, long max_events) {
  const int m0 = sys.mode_index(mode);
  const Vec p0 = p0_given.value_or(Vec());
  if (x0.size() != sys.dimension(m0))
    throw py::value_error(fmt::format("run: x0 has {} components, mode '{}' has dimension {}",
                                      x0.size(), sys.mode_name(m0), sys.dimension(m0)));
  if (!(t_end > t0)) throw py::value_error(fmt::format("run: t_end {} must exceed t0 {}", t_end, t0));
  if (!(rtol > 0) || !(atol > 0)) throw py::value_error("run: rtol and atol must be > 0");
  if (method != "adams" && method != "bdf")
    throw py::value_error("run: method '" + method + "' (allowed: adams, bdf)");
  hybrid::CvodeOptions co;
  co.rtol = rtol;
  co.atol = atol;
  co.method = method == "bdf" ? hybrid::CvodeMethod::BDF : hybrid::CvodeMethod::Adams;
  hybrid::CvodeBackend backend(co);
  hybrid::SimulatorOptions so;
  so.sample_dt = sample_dt;
  so.zeno_events = zeno_events;
  so.zeno_window = zeno_window;
  so.max_events = max_events;
  const hybrid::Simulator simulator(sys, backend, so);
  const double T = sys.period();
  const long calls0 = sys.callbacks();
  hybrid::Trajectory tr;
  {
    py::gil_scoped_release release;
    tr = simulator.run(m0, x0, p0, hybrid::TimePoint::from_seconds(t0, T),
                       hybrid::TimePoint::from_seconds(t_end, T));
  }
  int width_x = 0, width_p = 0;
  for (int i = 0; i < sys.mode_count(); ++i) width_x = std::max(width_x, sys.dimension(i));
  for (const auto& e : tr.events)
    width_p = std::max({width_p, static_cast<int>(e.p_before.size()), static_cast<int>(e.p_after.size())});
  const size_t ne = tr.events.size(), ns = tr.samples.size();
  py::array_t<double> et(ne);
  py::array_t<int> eg(ne), emb(ne), ema(ne);
  py::array_t<bool> eamb(ne);
  py::list names;
  for (size_t i = 0; i < ne; ++i) {
    const auto& e = tr.events[i];
    et.mutable_at(i) = e.t.seconds(T);
    eg.mutable_at(i) = e.guard;
    emb.mutable_at(i) = e.mode_before;
    ema.mutable_at(i) = e.mode_after;
    eamb.mutable_at(i) = e.ambiguous;
    names.append(e.name);
  }
  py::dict events;
  events["t"] = et;
  events["name"] = names;
  events["guard"] = eg;
  events["mode_before"] = emb;
  events["mode_after"] = ema;
  events["ambiguous"] = eamb;
  events["x_before"] = padded(ne, width_x, [&](size_t i) -> const hybrid::RecordVec& { return tr.events[i].x_before; });
  events["x_after"] = padded(ne, width_x, [&](size_t i) -> const hybrid::RecordVec& { return tr.events[i].x_after; });
  events["p_before"] = padded(ne, width_p, [&](size_t i) -> const hybrid::RecordVec& { return tr.events[i].p_before; });
  events["p_after"] = padded(ne, width_p, [&](size_t i) -> const hybrid::RecordVec& { return tr.events[i].p_after; });
  py::array_t<double> st(ns);
  py::array_t<int> smode(ns);
  for (size_t i = 0; i < ns; ++i) {
    st.mutable_at(i) = tr.samples[i].t.seconds(T);
    smode.mutable_at(i) = tr.segments[tr.samples[i].segment].mode;
  }
  py::dict samples;
  samples["t"] = st;
  samples["mode"] = smode;
  samples["x"] = padded(ns, width_x, [&](size_t i) -> const Vec& { return tr.samples[i].x; });
  const auto& bs = backend.stats();
  py::dict stats;
  stats["steps"] = bs.steps;
  stats["rhs_evals"] = bs.rhs_evals;
  stats["guard_evals"] = bs.guard_evals;
  stats["segments"] = bs.segments;
  stats["python_callbacks"] = sys.callbacks() - calls0;
  py::dict out;
  out["events"] = events;
  out["samples"] = samples;
  out["final"] = py::dict(py::arg("mode") = tr.final_mode, py::arg("t") = tr.final_t.seconds(T),
                          py::arg("x") = tr.final_x, py::arg("p") = tr.final_p);
  out["stats"] = stats;
  out["method"] = backend.description() + "; event layer of hybrid/event_isolation.hpp on Python "
                                          "guards (no spans: sampled at each mode's max_step)";
  out["modes"] = [&] {
    py::list l;
    for (int i = 0; i < sys.mode_count(); ++i) l.append(sys.mode_name(i));
    return l;
  }();
  return out;
}

}  // namespace

void bind_hybrid(py::module_& m) {
  py::class_<PyGuard>(m, "Guard",
                      "A guard (witness) function of a mode: the event fires where value(t, x, p) "
                      "crosses zero in `direction` (falling, rising, either); reset(t, x, p) "
                      "returns (mode, x) or (mode, x, p) of the mode entered, or None to end the "
                      "run there; rate(t, x, p) is d value / dt along the flow (optional: with it, "
                      "a dip through zero and back between two samples is found).")
      .def(py::init([](std::string name, py::object value, py::object reset, const std::string& direction,
                       py::object rate, double scale) {
             if (!PyCallable_Check(value.ptr())) throw py::type_error("Guard '" + name + "': value is not callable");
             return PyGuard{std::move(name), std::move(value), std::move(reset), std::move(rate),
                            crossing_of(direction), scale};
           }),
           py::arg("name"), py::arg("value"), py::arg("reset") = py::none(),
           py::arg("direction") = "falling", py::arg("rate") = py::none(), py::arg("scale") = 0.0)
      .def_readonly("name", &PyGuard::name);
  py::class_<PyMode>(m, "Mode",
                     "A mode: its name, state dimension (0 allowed), field(t, x, p) -> dx/dt, "
                     "guards in priority order (the first listed wins a tie), and max_step (s): "
                     "the guards are sampled at least this often.")
      .def(py::init([](std::string name, int dimension, py::object field, std::vector<PyGuard> guards,
                       double max_step) {
             if (!(max_step > 0)) throw py::value_error("Mode '" + name + "': max_step must be > 0");
             return PyMode{std::move(name), dimension, std::move(field), std::move(guards), max_step};
           }),
           py::arg("name"), py::arg("dimension"), py::arg("field") = py::none(),
           py::arg("guards") = std::vector<PyGuard>{},
           py::arg("max_step") = std::numeric_limits<double>::infinity())
      .def_readonly("name", &PyMode::name)
      .def_readonly("dimension", &PyMode::dimension);
  py::class_<PyHybridSystem>(m, "HybridSystem",
                             "A hybrid automaton from Python callables, run by the library's "
                             "event layer on CVODE. With period T > 0 the system is T-periodic "
                             "and callbacks see the local time in [0, T).")
      .def(py::init<std::vector<PyMode>, double>(), py::arg("modes"), py::arg("period") = 0.0)
      .def("run", &run_system, py::arg("mode"), py::arg("x0"), py::arg("t_end"),
           py::arg("p0") = py::none(), py::arg("t0") = 0.0, py::arg("rtol") = 1e-10,
           py::arg("atol") = 1e-12, py::arg("method") = "adams", py::arg("sample_dt") = 0.0,
           py::arg("zeno_events") = 1000, py::arg("zeno_window") = 1e-6,
           py::arg("max_events") = 50'000'000L,
           "Runs from (mode, x0, p0) at t0 to t_end: a dict with events (t, name, guard, "
           "mode_before, mode_after, ambiguous, x_before, x_after, p_before, p_after: states "
           "NaN-padded to the widest mode), samples (t, mode, x every sample_dt), final, stats "
           "(backend counters and python_callbacks), method and modes.")
      .def_property_readonly("modes", [](const PyHybridSystem& s) {
        std::vector<std::string> n;
        for (int i = 0; i < s.mode_count(); ++i) n.push_back(s.mode_name(i));
        return n;
      });
}

}  // namespace vibrocoat::python
