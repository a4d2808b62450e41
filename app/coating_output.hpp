/// `vibrocoat dem --spray`: the coating spray's parameters (the spray_* keys of dem_schema) and
/// its output files: coating.csv (one row per tablet), passes.csv, cov_vs_time.csv,
/// coating_summary.json and the plots of scripts/plot_coating.py.
#pragma once
#include <filesystem>
#include <memory>

#include "app/schema_flags.hpp"
#include "coating/coating_observer.hpp"
#include "dem_lite/simulation.hpp"

namespace vibrocoat::app {

/// The spray observer attached to `sim` when --spray is set (nullptr otherwise); bad spray keys
/// throw InputError at their source. Call before start() or restore().
std::unique_ptr<coating::CoatingObserver> attach_coating(const ParamSet& params,
                                                         dem::Simulation& sim);

/// Writes the coating files into dir; `wall_seconds` is this run's DEM wall time (for the share
/// spent in the spray).
void write_coating_outputs(const std::filesystem::path& dir, const coating::CoatingObserver& obs,
                           const dem::Simulation& sim, double wall_seconds, bool plot);

}  // namespace vibrocoat::app
