/// The single-tablet job shared by the CLI (`trajectory`, `compare`, ...) and the Python package:
/// one run of the DrumTablet model from its resolved keys (params/tablet_keys.hpp), timed, and
/// the fields of its summary.json. Writing files (events.csv, trajectory.csv, the plot) is the
/// caller's business: a streamed run hands every event and dense sample to a
/// hybrid::TrajectorySink as it happens and keeps only counts, so its memory does not grow with
/// t_end; an in-memory run (run_timed) keeps the whole hybrid::Trajectory.
#pragma once
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "hybrid/backend.hpp"
#include "hybrid/models/tablet_run.hpp"
#include "hybrid/simulator.hpp"
#include "params/param_set.hpp"

namespace vibrocoat::runs {

/// A run's events counted by name as they happen (or from a stored trajectory).
struct EventTally {
  std::map<std::string, long> counts;  // by event name, sorted
  long events = 0, ambiguous = 0;
  void add(const hybrid::EventRecord& e);
  static EventTally of(const hybrid::Trajectory& trajectory);
};

/// One run with its timing; `repeats` runs of the same trajectory and the median wall time per
/// run. The run's trajectory is empty for a streamed run (TabletJobOptions::keep_trajectory).
struct TimedTabletRun {
  hybrid::models::TabletRun run;
  EventTally tally;                   // of the last run
  double wall_seconds = 0;            // total over all repeats
  double median_seconds_per_run = 0;
  int repeats = 1;
  hybrid::BackendStats stats;         // of the last run
  bool interrupted = false;           // stopped by TabletJobOptions::stop_requested
  int signal = 0;                     // its return value
};

struct TabletJobOptions {
  int repeat = 1;                 // runs of the same trajectory (timing); at least one
  bool keep_trajectory = true;    // false: bounded memory, the run is seen only by `sink`
  bool dense_output = true;       // false: no dense samples whatever samples_per_period says
  /// Sees the first run's events and dense samples as they happen (its wall time includes them).
  hybrid::TrajectorySink* sink = nullptr;
  /// Checked after every event: a signal number ends the run there (the event finished, then the
  /// "end" record), 0 goes on. The CLI passes its signal flag, Python its KeyboardInterrupt check.
  std::function<int()> stop_requested;
};

/// Runs `model` with `backend` from the keys psi0, t_end and the simulator options of `params`
/// (params::simulator_options). A stopped run's omega_circ is taken over the time it reached
/// (TabletRun::t_reached).
TimedTabletRun run_tablet_job(const hybrid::models::DrumTablet& model, hybrid::Backend& backend,
                              const params::ParamSet& params, const TabletJobOptions& options);

/// run_tablet_job keeping the whole trajectory, `repeat` times.
TimedTabletRun run_timed(const hybrid::models::DrumTablet& model, hybrid::Backend& backend,
                         const params::ParamSet& params, int repeat);

/// summary.json of a tablet run, in its key order: omega_circ (definition A) and its
/// normalisation, psi0, psi_end, t_end, t_reached and interrupted, event counts by name,
/// ambiguous events, the backend and its tolerances (rtol/atol, or dt for euler), omega, period,
/// the mu = inf impact rule, timing, backend counters and every parameter as text. Doubles follow
/// runs/json.hpp.
nlohmann::ordered_json tablet_summary(const hybrid::models::DrumTablet& model,
                                      const hybrid::Backend& backend,
                                      const params::ParamSet& params, const TimedTabletRun& timed);

}  // namespace vibrocoat::runs
