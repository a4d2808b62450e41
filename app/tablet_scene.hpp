/// One timed single-tablet run from its resolved keys (params/tablet_keys.hpp) and its output
/// writers (events.csv, trajectory.csv, summary.json, trajectory.png).
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/output.hpp"
#include "app/schema_flags.hpp"
#include "hybrid/backend.hpp"
#include "params/tablet_keys.hpp"
#include "hybrid/models/tablet_run.hpp"

namespace vibrocoat::app {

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
