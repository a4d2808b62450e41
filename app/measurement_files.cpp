#include "app/measurement_files.hpp"

#include <fmt/format.h>

#include "runs/atomic_file.hpp"
#include "runs/dem_job_series.hpp"

namespace vibrocoat::app {

void write_measurement_files(const std::filesystem::path& dir, const dem::Measurements& m) {
  // Streamed through a buffer: the samples are not held a second time as text.
  runs::AtomicFileStream csv(dir / runs::kOmegaSamplesName);
  csv.write(runs::kOmegaSamplesHeader);
  for (const auto& q : m.omega_samples()) csv.write(runs::omega_sample_row(q));
  csv.commit();
  runs::AtomicFileStream cen(dir / runs::kCentroidName);
  cen.write(runs::kCentroidHeader);
  for (const auto& q : m.centroid()) cen.write(runs::centroid_row(q));
  cen.commit();
}

}  // namespace vibrocoat::app
