/// The DEM measurements' data files of series held in memory (`analyze`; `dem` streams them as it
/// runs, runs/dem_job_series.hpp, in the same rows): omega_samples.csv (t,particle,omega_circ) and
/// centroid.csv (t,y,y_drum), written atomically.
#pragma once
#include <filesystem>

#include "dem_lite/measurements.hpp"

namespace vibrocoat::app {

void write_measurement_files(const std::filesystem::path& dir, const dem::Measurements& m);

}  // namespace vibrocoat::app
