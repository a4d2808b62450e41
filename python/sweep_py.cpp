// sweep/ in Python: `_sweep(kind, scene, grid, out, jobs, keys, shard)`, the machinery of
// `vibrocoat sweep` (sweep/sweep.hpp: one directory per point, resumable, shardable, points in a
// pool of threads) with the point jobs built from the library rooms (runs/; a `sweep` scene's
// series x x_values grid of trajectory points from sweep/circulation_curves.hpp), then merged.csv
// and runs.csv written as `vibrocoat sweep --merge` writes them once every point is done; returns
// merged.csv's text of the points done (vibrocoat/__init__.py's sweep() turns it into arrays).
// Runs hold no GIL.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "hybrid/models/drum_tablet.hpp"
#include "params/bifurcation_keys.hpp"
#include "params/crosscheck_keys.hpp"
#include "params/dem_keys.hpp"
#include "params/input_error.hpp"
#include "params/sweep_keys.hpp"
#include "params/tablet_keys.hpp"
#include "python/bindings.hpp"
#include "python/python_stop.hpp"
#include "runs/atomic_file.hpp"
#include "runs/bifurcation_job.hpp"
#include "runs/crosscheck_job.hpp"
#include "runs/dem_job.hpp"
#include "runs/json.hpp"
#include "runs/tablet_files.hpp"
#include "sweep/circulation_curves.hpp"
#include "sweep/merge.hpp"
#include "sweep/sweep.hpp"

namespace vibrocoat::python {
namespace {

namespace fs = std::filesystem;
using params::InputError;
using params::ParamSet;

/// A point of kind `trajectory`: events.csv, trajectory.csv and summary.json, as the CLI writes
/// them (runs/tablet_files.hpp); never a figure (no_plot is the CLI's).
void trajectory_point(ParamSet& p, const fs::path& dir) {
  const hybrid::models::DrumTablet model(params::tablet_params(p));
  auto backend = params::make_backend(p);
  runs::write_tablet_run(dir, model, *backend, p, static_cast<int>(p.integer("repeat")));
}

/// A point of kind `bifurcation`: the result files and summary.json (runs/bifurcation_job.hpp).
void bifurcation_point(ParamSet& p, const fs::path& dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  runs::BifurcationStudy study = runs::bifurcation_study(p);
  runs::run_analysis(study);
  runs::write_analysis_files(study, p, dir);
  runs::run_pd_boundary(study, p);
  runs::write_boundary_files(study, p, dir);
  runs::write_bifurcation_summary(
      study, p, dir, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
}

/// A point of kind `dem`: the run's checkpoints and snapshots, summary.json and, with spray or
/// record_wall_impacts, their files (runs/dem_job.hpp); the measurement CSVs are the CLI's.
void dem_point(ParamSet& p, const fs::path& dir) {
  runs::DemJob job(p);
  job.start();
  runs::DemJobOptions opt;
  opt.dir = dir;
  opt.snapshot_interval = p.real("snapshot_interval");
  opt.checkpoint_interval = p.real("checkpoint_interval");
  const runs::DemJobResult result = job.run(opt);
  job.write_outputs(dir, result);
}

/// A point of kind `crosscheck`: crosscheck.csv and summary.json (runs/crosscheck_job.hpp).
void crosscheck_point(ParamSet& p, const fs::path& dir) {
  const runs::CrosscheckJob job(p);
  job.write_outputs(dir, job.run());
}

/// The job at each point of a sweep of scenes of `kind` (a `sweep` scene's points are
/// trajectories).
sweep::Job point_job(const std::string& kind) {
  if (kind == "trajectory" || kind == "sweep") return {"trajectory", params::trajectory_schema, trajectory_point};
  if (kind == "bifurcation") return {kind, params::bifurcation_schema, bifurcation_point};
  if (kind == "dem") return {kind, params::dem_schema, dem_point};
  if (kind == "crosscheck") return {kind, params::crosscheck_schema, crosscheck_point};
  throw InputError(fmt::format("sweep: kind '{}' cannot be swept (allowed: trajectory, "
                               "bifurcation, dem, crosscheck, sweep)", kind));
}

std::string run_sweep(const std::string& kind, const std::string& scene,
                   const std::vector<std::string>& grid_args, const std::string& out,
                   std::size_t jobs, const py::dict& keys, const std::string& shard_text) {
  const sweep::Job job = point_job(kind);
  // A `sweep` scene's own grid (series x x_values) comes first, as `vibrocoat sweep` takes it.
  ParamSet base(job.schema());
  sweep::Grid grid;
  if (kind == "sweep")
    std::tie(base, grid) = sweep::curves_grid(scene_and_keywords(params::sweep_schema(), scene, keys), job.schema());
  else
    base = scene_and_keywords(job.schema(), scene, keys);
  for (const auto& g : grid_args) grid.push_back(sweep::parse_axis(g, base));
  if (grid.empty()) throw InputError("sweep: grid is empty (give grid={KEY: VALUES, ...})");
  const sweep::Shard shard = shard_text.empty() ? sweep::Shard{} : sweep::parse_shard(shard_text, "keyword shard");
  const sweep::Plan plan = sweep::make_plan(job, base, grid);
  PythonStop stop;
  sweep::RunReport report;
  sweep::Merged merged;
  {
    py::gil_scoped_release release;
    sweep::SweepOptions options;
    options.out = out;
    options.shard = shard;
    options.workers = jobs;
    options.stop_requested = [&stop] { return stop() != 0; };
    report = sweep::run(plan, options);
    // merged.csv and runs.csv once every point is done (by this call or the other shards').
    if (!stop.raised() && report.failed.empty()) merged = sweep::merge_if_complete(out);
  }
  if (stop.raised()) stop.rethrow();  // the points under way finished; the rest run next time
  if (!report.failed.empty()) {
    std::string what;
    bool all_input = true;
    for (const auto& f : report.failed) {
      what += fmt::format("\n  point {}: {}", f.point, f.message);
      all_input = all_input && f.input_error;
    }
    const std::string msg = fmt::format("sweep: {} of {} points failed (the others are kept in {}; "
                                        "the same call again retries the failed ones):{}",
                                        report.failed.size(), report.selected, out, what);
    if (all_input) throw InputError(msg);
    throw std::runtime_error(msg);
  }
  return merged.merged.csv();
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("_sweep", &run_sweep, py::arg("kind"), py::arg("scene"), py::arg("grid"), py::arg("out"),
        py::arg("jobs"), py::arg("keys"), py::arg("shard"));
}

}  // namespace vibrocoat::python
