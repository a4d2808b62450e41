/// The single-tablet job shared by the CLI (`trajectory`, `compare`, ...) and the Python package:
/// one run of the DrumTablet model from its resolved keys (params/tablet_keys.hpp), timed, and
/// the fields of its summary.json. Writing files (events.csv, trajectory.csv, the plot) is the
/// caller's business.
#pragma once
#include <nlohmann/json.hpp>

#include "hybrid/backend.hpp"
#include "hybrid/models/tablet_run.hpp"
#include "params/param_set.hpp"

namespace vibrocoat::runs {

/// One run with its timing; `repeats` runs of the same trajectory (the outputs are the last run's)
/// and the median wall time per run.
struct TimedTabletRun {
  hybrid::models::TabletRun run;
  double wall_seconds = 0;            // total over all repeats
  double median_seconds_per_run = 0;
  int repeats = 1;
  hybrid::BackendStats stats;         // of the last run
};

/// Runs `model` with `backend` from the keys psi0, t_end and the simulator options of `params`
/// (params::simulator_options), `repeat` times (at least once).
TimedTabletRun run_timed(const hybrid::models::DrumTablet& model, hybrid::Backend& backend,
                         const params::ParamSet& params, int repeat);

/// summary.json of a tablet run, in its key order: omega_circ (definition A) and its
/// normalisation, psi0, psi_end, t_end, event counts by name, ambiguous events, the backend and
/// its tolerances (rtol/atol, or dt for euler), omega, period, the mu = inf impact rule, timing,
/// backend counters and every parameter as text. Doubles follow runs/json.hpp.
nlohmann::ordered_json tablet_summary(const hybrid::models::DrumTablet& model,
                                      const hybrid::Backend& backend,
                                      const params::ParamSet& params, const TimedTabletRun& timed);

}  // namespace vibrocoat::runs
