/// The DEM measurements' data files, shared by `dem` and `analyze`: omega_samples.csv
/// (t,particle,omega_circ) and centroid.csv (t,y,y_drum), written atomically.
#pragma once
#include <filesystem>

#include "dem_lite/measurements.hpp"

namespace vibrocoat::app {

void write_measurement_files(const std::filesystem::path& dir, const dem::Measurements& m);

}  // namespace vibrocoat::app
