/// The single-tablet parameters as a schema (INTERFACE.md's parameter table; flags and scene
/// keys alike), and what they build: the DrumTablet model, the backend, the simulator options,
/// and the per-run output writers (events.csv, trajectory.csv, summary.json, trajectory.png).
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/output.hpp"
#include "app/parameters.hpp"
#include "hybrid/backend.hpp"
#include "hybrid/models/tablet_run.hpp"

namespace vibrocoat::app {

/// a_over_R, Fr, mu, mu_inf_impact, restitution, R, g, capture_speed.
std::vector<ParamSpec> tablet_model_schema();
/// backend, method, rtol, atol, dt.
std::vector<ParamSpec> backend_schema();
/// psi0, t_end, samples_per_period.
std::vector<ParamSpec> tablet_run_schema();
/// All of the above.
std::vector<ParamSpec> tablet_schema();

hybrid::models::DrumTabletParams tablet_params(const ParamSet& params);
std::unique_ptr<hybrid::Backend> make_backend(const ParamSet& params);
hybrid::SimulatorOptions simulator_options(const ParamSet& params,
                                           const hybrid::models::DrumTablet& model);

/// One run with its timing; `repeat` runs the same trajectory that many times (outputs from the
/// last run) and reports the median wall time per run.
struct TimedTabletRun {
  hybrid::models::TabletRun run;
  double wall_seconds = 0;           // total over all repeats
  double median_seconds_per_run = 0;
  int repeats = 1;
  hybrid::BackendStats stats;        // of the last run
};
TimedTabletRun run_timed(const hybrid::models::DrumTablet& model, hybrid::Backend& backend,
                         const ParamSet& params, int repeat);

/// Writes events.csv, trajectory.csv, summary.json into `dir` (atomically) and, unless
/// `plot` is false, trajectory.png.
void write_tablet_outputs(const std::filesystem::path& dir, const hybrid::models::DrumTablet& model,
                          const hybrid::Backend& backend, const ParamSet& params,
                          const TimedTabletRun& timed, bool plot);

/// The summary.json fields (also used by the sweep and compare commands).
JsonObject tablet_summary(const hybrid::models::DrumTablet& model, const hybrid::Backend& backend,
                          const ParamSet& params, const TimedTabletRun& timed);

}  // namespace vibrocoat::app
