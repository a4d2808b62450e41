/// `vibrocoat dem --spray`: the coating output files (the spray observer itself is attached by
/// runs/dem_job.hpp): coating.csv (one row per tablet), passes.csv, cov_vs_time.csv,
/// coating_summary.json and the plots of scripts/plot_coating.py.
#pragma once
#include <filesystem>
#include <memory>

#include "app/schema_flags.hpp"
#include "coating/coating_observer.hpp"
#include "dem_lite/simulation.hpp"

namespace vibrocoat::app {

/// Writes the coating files into dir; `cfg` is the run's scene, `wall_seconds` this run's DEM wall
/// time (for the share spent in the spray).
void write_coating_outputs(const std::filesystem::path& dir, const coating::CoatingObserver& obs,
                           const dem::DemConfig& cfg, double wall_seconds, bool plot);

}  // namespace vibrocoat::app
