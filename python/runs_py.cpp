// runs/ in Python: the jobs the CLI runs, from the same keys. `trajectory(**keys)` (one tablet,
// timed; .events and .samples by the CSV column names, .summary = summary.json),
// `trajectories(threads=0, **keys)` (keys given as sequences are swept, runs in parallel
// threads), `_bifurcation(**keys)` (the result files' texts, parsed by vibrocoat/__init__.py) and
// `dem(progress=None, out=..., **keys)` (the DEM job: progress callback, Ctrl-C writes a checkpoint
// as SIGINT does for the CLI; the coating results and wall impacts as numpy arrays) and
// `_crosscheck(scene, out, keys)` (the cross-check's crosscheck.csv text and summary, parsed by
// vibrocoat/__init__.py). Every run holds no GIL.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <fstream>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <exception>
#include <memory>
#include <optional>
#include <thread>
#include <utility>

#include "params/bifurcation_keys.hpp"
#include "params/crosscheck_keys.hpp"
#include "params/dem_keys.hpp"
#include "params/tablet_keys.hpp"
#include "runs/bifurcation_job.hpp"
#include "runs/crosscheck_job.hpp"
#include "runs/dem_coating.hpp"
#include "runs/dem_job.hpp"
#include "runs/dem_job_series.hpp"
#include "runs/json.hpp"
#include "runs/tablet_job.hpp"
#include "runs/tablet_tables.hpp"
#include "python/bindings.hpp"
#include "python/python_stop.hpp"

namespace vibrocoat::python {
namespace {

using hybrid::models::DrumTablet;

/// A JSON value as Python objects (numbers exact: the same doubles summary.json prints).
py::object to_python(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default: return py::none();
  }
}

/// A numpy array that owns `v` (moved to the heap; no copy of the data).
template <class T>
py::array_t<T> owning_array(std::vector<T>&& v) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(static_cast<py::ssize_t>(heap->size()), heap->data(), owner);
}

/// One member of every row, as a numpy array.
template <class Row, class T>
py::array_t<T> column(const std::vector<Row>& rows, T Row::*member) {
  std::vector<T> v;
  v.reserve(rows.size());
  for (const Row& r : rows) v.push_back(r.*member);
  return owning_array(std::move(v));
}

template <class Row>
py::array text_column(const std::vector<Row>& rows, std::string Row::*member) {
  py::list l;
  for (const Row& r : rows) l.append(py::str(r.*member));
  return py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "U");
}

/// One single-tablet run and what it recorded.
struct TabletResult {
  std::shared_ptr<const DrumTablet> model;
  runs::TimedTabletRun timed;
  nlohmann::ordered_json summary;
  std::string backend;
};

TabletResult run_tablet_job(const params::ParamSet& p) {
  TabletResult r;
  r.model = std::make_shared<const DrumTablet>(params::tablet_params(p));
  auto backend = params::make_backend(p);
  r.timed = runs::run_timed(*r.model, *backend, p, 1);
  r.summary = runs::tablet_summary(*r.model, *backend, p, r.timed);
  r.backend = backend->name();
  return r;
}

/// The Python object of a run: tables built on first access (numpy is imported then).
class PyTrajectory {
 public:
  explicit PyTrajectory(TabletResult r) : r_(std::move(r)) {}
  double omega_circ() const { return r_.timed.run.omega_circ; }
  double omega_circ_normalized() const { return r_.timed.run.omega_circ_normalized; }
  py::object summary() const {
    if (!summary_) summary_ = to_python(r_.summary);
    return *summary_;
  }
  py::object events() const {
    if (!events_) {
      const std::vector<runs::EventRow> e = runs::event_table(*r_.model, r_.timed.run.trajectory);
      py::dict d;
      d["t"] = column(e, &runs::EventRow::t);
      d["event"] = text_column(e, &runs::EventRow::event);
      d["mode"] = text_column(e, &runs::EventRow::mode);
      d["psi"] = column(e, &runs::EventRow::psi);
      d["phase"] = column(e, &runs::EventRow::phase);
      d["xd"] = column(e, &runs::EventRow::xd);
      d["yd"] = column(e, &runs::EventRow::yd);
      d["ambiguous"] = column(e, &runs::EventRow::ambiguous);
      d["cycle"] = column(e, &runs::EventRow::cycle);
      events_ = d;
    }
    return *events_;
  }
  py::object samples() const {
    if (!samples_) {
      const std::vector<runs::PathRow> s = runs::path_table(*r_.model, r_.timed.run.trajectory);
      py::dict d;
      d["t"] = column(s, &runs::PathRow::t);
      d["mode"] = text_column(s, &runs::PathRow::mode);
      d["psi"] = column(s, &runs::PathRow::psi);
      d["xd"] = column(s, &runs::PathRow::xd);
      d["yd"] = column(s, &runs::PathRow::yd);
      d["phase"] = column(s, &runs::PathRow::phase);
      samples_ = d;
    }
    return *samples_;
  }
  const TabletResult& result() const { return r_; }

 private:
  TabletResult r_;
  mutable std::optional<py::object> summary_, events_, samples_;
};

py::dict sweep(const py::kwargs& kw, int threads) {
  // Keys given as sequences (not strings) are swept together; the others are shared.
  auto np = py::module_::import("numpy");
  std::vector<std::string> swept;
  py::ssize_t n = -1;
  for (const auto& [k, v] : kw) {
    if (py::isinstance<py::str>(v) || !(py::hasattr(v, "__len__") && py::hasattr(v, "__getitem__"))) continue;
    const py::ssize_t len = py::len(v);
    const std::string key = py::str(k).cast<std::string>();
    if (n >= 0 && len != n)
      throw py::value_error(fmt::format("trajectories: keyword {} has {} values, the others {}", key, len, n));
    n = len;
    swept.push_back(key);
  }
  if (n < 0) n = 1;
  std::vector<params::ParamSet> sets;
  sets.reserve(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    py::kwargs one;
    for (const auto& [k, v] : kw) {
      const std::string key = py::str(k).cast<std::string>();
      one[k] = std::find(swept.begin(), swept.end(), key) != swept.end()
                   ? py::reinterpret_borrow<py::object>(v)[py::int_(i)]
                   : py::reinterpret_borrow<py::object>(v);
    }
    sets.push_back(keywords_to_params(params::tablet_schema(), one));
  }
  std::vector<double> omega(n), omega_n(n), psi_end(n), wall(n);
  std::vector<long> events(n);
  std::vector<std::exception_ptr> errors(n);
  {
    py::gil_scoped_release release;
    const int workers = std::max(1, std::min<int>(static_cast<int>(n),
                                                  threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency())));
    std::atomic<py::ssize_t> next{0};
    auto work = [&] {
      for (py::ssize_t i; (i = next++) < n;) {
        try {
          const TabletResult r = run_tablet_job(sets[i]);
          omega[i] = r.timed.run.omega_circ;
          omega_n[i] = r.timed.run.omega_circ_normalized;
          psi_end[i] = r.timed.run.psi_end;
          events[i] = static_cast<long>(r.timed.run.trajectory.events.size());
          wall[i] = r.timed.wall_seconds;
        } catch (...) {
          errors[i] = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);  // the first failing run, in input order
  py::dict out;
  for (const auto& key : swept) out[key.c_str()] = np.attr("asarray")(kw[key.c_str()]);
  out["omega_circ"] = owning_array(std::move(omega));
  out["omega_circ_normalized"] = owning_array(std::move(omega_n));
  out["psi_end"] = owning_array(std::move(psi_end));
  out["events"] = owning_array(std::move(events));
  out["wall_seconds"] = owning_array(std::move(wall));
  return out;
}

py::dict bifurcation_texts(const py::kwargs& kw) {
  const params::ParamSet p = keywords_to_params(params::bifurcation_schema(), kw);
  PythonStop stop;
  py::dict out;
  std::string diagram, branches, special, boundary, curve;
  nlohmann::ordered_json summary;
  {
    py::gil_scoped_release release;
    const auto wall0 = std::chrono::steady_clock::now();
    runs::BifurcationStudy study = runs::bifurcation_study(p, [&stop] { return stop() != 0; });
    try {
      runs::run_analysis(study);
      runs::run_pd_boundary(study, p, [&stop](const char*) {
        if (stop()) throw bifurcation::Cancelled("interrupted");
      });
    } catch (const bifurcation::Cancelled&) {
      if (!stop.raised()) throw;
      py::gil_scoped_acquire gil;
      stop.rethrow();
    }
    diagram = runs::orbit_diagram_csv(study);
    branches = runs::branches_csv(study);
    special = runs::bifurcations_json(study, p);
    boundary = runs::pd_boundary_csv(study, p);
    curve = runs::pd_curve_csv(study);
    summary = runs::bifurcation_summary(
        study, p, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
  }
  out["orbit_diagram.csv"] = diagram;
  out["branches.csv"] = branches;
  out["bifurcations.json"] = special;
  out["pd_boundary.csv"] = boundary;
  out["pd_curve.csv"] = curve;
  out["summary"] = to_python(summary);
  return out;
}

/// The three columns of a streamed series file (runs/dem_job_series.hpp) with header `header`.
std::array<std::vector<double>, 3> read_series(const std::filesystem::path& file,
                                               const char* header) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line) || line + "\n" != header)
    throw std::runtime_error(fmt::format("dem: {} is missing or has no header {}", file.string(),
                                         header));
  std::array<std::vector<double>, 3> cols;
  while (std::getline(in, line)) {
    const char* at = line.data();
    const char* end = line.data() + line.size();
    for (int c = 0; c < 3; ++c) {
      double v = 0;
      const auto r = std::from_chars(at, end, v);
      if (r.ec != std::errc() || (c < 2 ? (r.ptr == end || *r.ptr != ',') : r.ptr != end))
        throw std::runtime_error(fmt::format("dem: {}: cannot read the row '{}'", file.string(), line));
      cols[c].push_back(v);
      at = r.ptr + 1;
    }
  }
  return cols;
}

/// A flag member of every row, as a numpy bool array.
template <class Row, class T>
py::array_t<bool> flag_column(const std::vector<Row>& rows, T Row::*member) {
  py::array_t<bool> a(static_cast<py::ssize_t>(rows.size()));
  auto cells = a.mutable_unchecked<1>();
  for (size_t i = 0; i < rows.size(); ++i) cells(static_cast<py::ssize_t>(i)) = rows[i].*member != 0;
  return a;
}

/// coating.csv, passes.csv, cov_vs_time.csv (numpy arrays by their columns; NaN for an empty
/// cell) and coating_summary.json, under the files' names; None each without the spray.
void add_coating(py::dict& out, const std::optional<runs::CoatingResult>& c) {
  if (!c) {
    for (const char* name : {"coating", "passes", "cov_vs_time", "coating_summary"})
      out[name] = py::none();
    return;
  }
  using T = runs::CoatingTabletRow;
  using P = runs::CoatingPassRow;
  py::dict tablets, passes, cov;
  tablets["particle"] = column(c->tablets, &T::particle);
  tablets["mass"] = column(c->tablets, &T::mass);
  tablets["mass_cap"] = column(c->tablets, &T::mass_cap);
  tablets["mass_band"] = column(c->tablets, &T::mass_band);
  tablets["passes"] = column(c->tablets, &T::passes);
  tablets["complete_passes"] = column(c->tablets, &T::complete_passes);
  tablets["exposure_time"] = column(c->tablets, &T::exposure_time);
  tablets["residence_mean"] = column(c->tablets, &T::residence_mean);
  tablets["cycle_mean"] = column(c->tablets, &T::cycle_mean);
  passes["particle"] = column(c->passes, &P::particle);
  passes["pass"] = column(c->passes, &P::pass);
  passes["enter"] = column(c->passes, &P::enter);
  passes["leave"] = column(c->passes, &P::leave);
  passes["residence"] = column(c->passes, &P::residence);
  passes["mass"] = column(c->passes, &P::mass);
  passes["complete"] = flag_column(c->passes, &P::complete);
  passes["cycle_to_next"] = column(c->passes, &P::cycle_to_next);
  cov["t"] = column(c->cov_vs_time, &coating::CovPoint::t);
  cov["cov_direct"] = column(c->cov_vs_time, &coating::CovPoint::cov);
  out["coating"] = tablets;
  out["passes"] = passes;
  out["cov_vs_time"] = cov;
  out["coating_summary"] = to_python(c->summary);
}

/// wall_impacts.csv's columns (axis_angle NaN for spheres; sticks, timed_out as bool).
py::dict wall_impact_columns(const std::vector<dem::WallImpact>& rows, const std::string& shape) {
  using W = dem::WallImpact;
  py::dict d;
  d["t"] = column(rows, &W::t);
  d["particle"] = column(rows, &W::particle);
  d["shape"] = py::module_::import("numpy").attr("full")(rows.size(), shape);
  d["steps"] = column(rows, &W::steps);
  for (const auto& [name, member] :
       std::initializer_list<std::pair<const char*, double W::*>>{
           {"psi", &W::psi}, {"vn_before", &W::vn_before}, {"vt_before", &W::vt_before},
           {"vn_after", &W::vn_after}, {"vt_after", &W::vt_after},
           {"vt_cross_after", &W::vt_cross_after}, {"slip_before", &W::slip_before},
           {"slip_t_before", &W::slip_t_before}, {"slip_after", &W::slip_after},
           {"slip_t_after", &W::slip_t_after}, {"slip_min", &W::slip_min},
           {"impulse_n", &W::impulse_n}, {"impulse_t", &W::impulse_t},
           {"axis_angle", &W::axis_angle}})
    d[name] = column(rows, member);
  d["sticks"] = flag_column(rows, &W::sticks);
  d["timed_out"] = flag_column(rows, &W::timed_out);
  return d;
}

py::dict run_dem(const py::kwargs& kw_all) {
  py::kwargs kw;
  py::object progress = py::none();
  std::string out_dir = "out/dem";
  for (const auto& [k, v] : kw_all) {
    const std::string key = py::str(k).cast<std::string>();
    if (key == "progress") progress = py::reinterpret_borrow<py::object>(v);
    else if (key == "out") out_dir = py::str(v).cast<std::string>();
    else kw[k] = v;
  }
  // Keys whose outputs only the CLI writes (LIGGGHTS decks, frames for `vibrocoat analyze`):
  // refused rather than accepted and silently without effect.
  for (const auto& [k, v] : kw) {
    const std::string key = py::str(k).cast<std::string>();
    for (const char* cli_only : {"export_liggghts", "export_spheres", "dump_frames"})
      if (key == cli_only)
        throw py::value_error(fmt::format(
            "dem: keyword {}: its outputs are written by the command line only (`vibrocoat dem "
            "--set {}=...`); vibrocoat.dem returns the summary, the measurement series, the "
            "coating results (spray) and the wall impacts (record_wall_impacts)",
            key, key));
  }
  const params::ParamSet p = keywords_to_params(params::dem_schema(), kw);
  runs::DemJob job(p);
  const std::filesystem::path dir(out_dir);
  std::string resumed;
  PythonStop stop;
  runs::DemJobOptions opt;
  opt.dir = dir;
  opt.snapshot_interval = p.real("snapshot_interval");
  opt.checkpoint_interval = p.real("checkpoint_interval");
  // progress: a callable taking a dict, or a tqdm-like bar (update(n), total).
  const bool bar = !progress.is_none() && py::hasattr(progress, "update");
  std::int64_t shown = 0;
  if (!progress.is_none())
    opt.on_progress = [&](const runs::DemProgress& pr) {
      py::gil_scoped_acquire gil;
      if (stop.raised()) return;
      try {
        if (bar) {
          if (shown == 0) {
            progress.attr("total") = pr.total;
            shown = pr.start;
            if (pr.start > 0) progress.attr("update")(pr.start);
          }
          progress.attr("update")(pr.step - shown);
          shown = pr.step;
        } else {
          progress(py::dict(py::arg("step") = pr.step, py::arg("total") = pr.total,
                            py::arg("start") = pr.start, py::arg("time") = pr.time,
                            py::arg("end_time") = pr.end_time, py::arg("final") = pr.final));
        }
      } catch (py::error_already_set& e) {
        stop.keep(std::move(e));  // stops the job at its next check, checkpoint written
      }
    };
  opt.stop_requested = [&stop] { return stop(); };
  runs::DemJobResult result;
  runs::DemOutputs files;
  {
    py::gil_scoped_release release;
    // The series go to out/omega_samples.csv and out/centroid.csv as the CLI writes them, so a
    // checkpoint of either front resumes in the other and the files continue byte for byte.
    job.stream_series(dir);
    if (p.flag("resume")) resumed = job.resume_latest(dir).string();
    else job.start();
    result = job.run(opt);
    if (!result.interrupted) files = job.write_outputs(dir, result);
  }
  if (result.interrupted && stop.raised()) stop.rethrow();
  // The whole series (also the part before a resume), read back from the files.
  auto omega = read_series(dir / runs::kOmegaSamplesName, runs::kOmegaSamplesHeader);
  auto cent = read_series(dir / runs::kCentroidName, runs::kCentroidHeader);
  std::vector<std::int64_t> particle(omega[1].begin(), omega[1].end());
  py::dict samples, centroid, out;
  samples["t"] = owning_array(std::move(omega[0]));
  samples["particle"] = owning_array(std::move(particle));
  samples["omega_circ"] = owning_array(std::move(omega[2]));
  centroid["t"] = owning_array(std::move(cent[0]));
  centroid["y"] = owning_array(std::move(cent[1]));
  centroid["y_drum"] = owning_array(std::move(cent[2]));
  out["summary"] = to_python(files.summary);
  out["omega_samples"] = samples;
  out["centroid"] = centroid;
  add_coating(out, files.coating);
  out["wall_impacts"] = job.wall_impacts()
                            ? wall_impact_columns(files.wall_impacts, job.wall_impacts()->shape())
                            : py::object(py::none());
  out["checkpoint"] = result.checkpoint.string();
  out["resumed_from"] = resumed.empty() ? py::object(py::none()) : py::str(resumed);
  out["dir"] = dir.string();
  return out;
}

/// The cross-check of the keys (defaults < the scene file < the keywords): crosscheck.csv's text
/// and summary.json, both also written into `out` unless it is empty; Ctrl-C stops it between
/// DEM chunks (out/crosscheck_partial.csv keeps the finished rows) and raises KeyboardInterrupt.
py::dict crosscheck(const std::string& scene, const std::string& out, const py::dict& keys) {
  const runs::CrosscheckJob job(scene_and_keywords(params::crosscheck_schema(), scene, keys));
  PythonStop stop;
  runs::CrosscheckOptions options;
  options.stop_requested = [&stop] { return stop(); };
  runs::CrosscheckResult r;
  {
    py::gil_scoped_release release;
    r = job.run(options);
    if (!out.empty()) job.write_outputs(out, r);
  }
  if (r.interrupted && stop.raised()) stop.rethrow();
  py::dict d;
  d["crosscheck.csv"] = r.csv;
  d["summary"] = to_python(r.summary);
  return d;
}

}  // namespace

void bind_runs(py::module_& m) {
  py::class_<PyTrajectory>(m, "Trajectory",
                           "One single-tablet run: omega_circ (rad/s, definition A), "
                           "omega_circ_normalized, summary (summary.json as a dict), events and "
                           "samples (dicts of numpy arrays by the columns of events.csv and "
                           "trajectory.csv).")
      .def_property_readonly("omega_circ", &PyTrajectory::omega_circ)
      .def_property_readonly("omega_circ_normalized", &PyTrajectory::omega_circ_normalized)
      .def_property_readonly("summary", &PyTrajectory::summary)
      .def_property_readonly("events", &PyTrajectory::events)
      .def_property_readonly("samples", &PyTrajectory::samples)
      .def("__repr__", [](const PyTrajectory& t) {
        return fmt::format("<vibrocoat.Trajectory omega_circ={:.9g} rad/s, {} events, {} backend>",
                           t.omega_circ(), t.result().timed.run.trajectory.events.size(),
                           t.result().backend);
      });
  m.def("trajectory",
        [](py::kwargs kw) {
          const params::ParamSet p = keywords_to_params(params::tablet_schema(), kw);
          py::gil_scoped_release release;
          return std::make_unique<PyTrajectory>(run_tablet_job(p));
        },
        "trajectory(**keys): one tablet in the rocking drum, every event located exactly (the "
        "CLI's `trajectory`; keys of parameters('trajectory')).");
  m.def("trajectories", [](int threads, py::kwargs kw) { return sweep(kw, threads); },
        py::arg("threads") = 0,
        "trajectories(threads=0, **keys): many runs in parallel threads (0: all cores). Keys "
        "given as sequences (e.g. Fr=np.linspace(1, 8, 50)) are swept together; the result is a "
        "dict of arrays: the swept keys, omega_circ, omega_circ_normalized, psi_end, events, "
        "wall_seconds.");
  m.def("_bifurcation", &bifurcation_texts);
  m.def("_crosscheck", &crosscheck, py::arg("scene"), py::arg("out"), py::arg("keys"));
  // For python/bench/overhead.py: the mean CPU time of this thread (the clock of Python's
  // time.thread_time) of the same job called `calls` times in C++, the baseline of
  // trajectory()'s per-call overhead; resolve_keys: the keys are resolved into a ParamSet inside
  // each call too (as the CLI does once per run), else once before.
  m.def("_job_seconds", [](int calls, bool resolve_keys, py::kwargs kw) {
    const params::ParamSet resolved = keywords_to_params(params::tablet_schema(), kw);
    std::vector<std::pair<std::string, std::string>> given;
    for (const auto& [k, v] : kw)
      for (const auto& [key, text] : resolved.as_text())
        if (key == py::str(k).cast<std::string>()) given.emplace_back(key, text);
    py::gil_scoped_release release;
    const auto thread_cpu_seconds = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    const double t0 = thread_cpu_seconds();
    for (int i = 0; i < calls; ++i) {
      if (!resolve_keys) {
        run_tablet_job(resolved);
        continue;
      }
      params::ParamSet p(params::tablet_schema());
      for (const auto& [key, text] : given) p.set_text(key, text, "keyword " + key);
      run_tablet_job(p);
    }
    return (thread_cpu_seconds() - t0) / calls;
  });
  m.def("dem", &run_dem,
        "dem(progress=None, out='out/dem', **keys): the DEM job of `vibrocoat dem` (keys of "
        "parameters('dem')); checkpoints and snapshots go to `out`. progress: a callable taking "
        "a dict (step, total, start, time, end_time, final) or a tqdm bar. Ctrl-C (or an error "
        "in progress) stops the run with a checkpoint written, as SIGINT does for the CLI; "
        "resume=True continues from the newest checkpoint in `out`, written by either front. "
        "The series are streamed to out/omega_samples.csv and out/centroid.csv as the CLI writes "
        "them; at the end summary.json, and with spray=True the coating files, with "
        "record_wall_impacts=True wall_impacts.csv, are written to `out` as the CLI writes them. "
        "Returns a dict: summary (summary.json), omega_samples and centroid (numpy arrays of "
        "those files' columns, the whole run's), coating, passes, cov_vs_time (numpy arrays of "
        "coating.csv's, passes.csv's and cov_vs_time.csv's columns, NaN for an empty cell) and "
        "coating_summary (coating_summary.json), wall_impacts (numpy arrays of wall_impacts.csv's "
        "columns; the fitted law is summary['wall_impacts']), each None when not asked for; "
        "checkpoint, resumed_from, dir.");
}

}  // namespace vibrocoat::python
