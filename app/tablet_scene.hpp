/// The output files of a single-tablet run (runs/tablet_job.hpp): events.csv, trajectory.csv,
/// summary.json and trajectory.png.
#pragma once
#include <filesystem>

#include "app/output.hpp"
#include "app/schema_flags.hpp"
#include "hybrid/backend.hpp"
#include "params/tablet_keys.hpp"
#include "runs/tablet_job.hpp"

namespace vibrocoat::app {

using runs::run_timed;
using runs::TimedTabletRun;

/// Writes events.csv, trajectory.csv, summary.json into `dir` (atomically) and, unless
/// `plot` is false, trajectory.png.
void write_tablet_outputs(const std::filesystem::path& dir, const hybrid::models::DrumTablet& model,
                          const hybrid::Backend& backend, const ParamSet& params,
                          const TimedTabletRun& timed, bool plot);

}  // namespace vibrocoat::app
