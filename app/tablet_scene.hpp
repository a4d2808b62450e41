/// The output files of a single-tablet run: events.csv, trajectory.csv and summary.json
/// (runs/tablet_files.hpp), then the CLI's trajectory.png.
#pragma once
#include <filesystem>
#include <functional>

#include "app/output.hpp"
#include "app/schema_flags.hpp"
#include "hybrid/backend.hpp"
#include "params/tablet_keys.hpp"
#include "runs/tablet_files.hpp"
#include "runs/tablet_job.hpp"

namespace vibrocoat::app {

using runs::run_timed;
using runs::TimedTabletRun;

/// runs::write_tablet_run (events.csv, trajectory.csv, summary.json into `dir`, streamed) and,
/// unless `plot` is false or the run was stopped, trajectory.png.
TimedTabletRun run_tablet_to_files(const std::filesystem::path& dir,
                                   const hybrid::models::DrumTablet& model,
                                   hybrid::Backend& backend, const ParamSet& params, int repeat,
                                   bool plot, std::function<int()> stop_requested = {});

}  // namespace vibrocoat::app
