#include "app/measurement_files.hpp"

#include <fmt/format.h>

#include "runs/atomic_file.hpp"

namespace vibrocoat::app {

void write_measurement_files(const std::filesystem::path& dir, const dem::Measurements& m) {
  // Streamed through a buffer: the samples are not held a second time as text.
  runs::AtomicFileStream csv(dir / "omega_samples.csv");
  csv.write("t,particle,omega_circ\n");
  for (const auto& q : m.omega_samples())
    csv.write(fmt::format("{:.9g},{},{:.9g}\n", q.t, q.particle, q.omega));
  csv.commit();
  runs::AtomicFileStream cen(dir / "centroid.csv");
  cen.write("t,y,y_drum\n");
  for (const auto& q : m.centroid())
    cen.write(fmt::format("{:.9g},{:.12g},{:.12g}\n", q.t, q.y, q.y_drum));
  cen.commit();
}

}  // namespace vibrocoat::app
