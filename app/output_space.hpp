/// Before a run that may write much: its output size, estimated, against the free space of the
/// file system that will hold it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "app/schema_flags.hpp"
#include "hybrid/models/drum_tablet.hpp"

namespace vibrocoat::app {

struct OutputEstimate {
  std::uint64_t bytes = 0;
  std::string basis;  // how it was estimated, for the message
};

/// events.csv + trajectory.csv of a tablet run: t_end / T periods times (samples_per_period dense
/// rows of kDenseRowBytes, plus kEventsPerPeriod events, each a row of both files; measured at
/// Fr 3, t_end 2e4 s: 4.0 events per period, 120 + 105 B per event).
inline constexpr double kDenseRowBytes = 100, kEventRowBytes = 225, kEventsPerPeriod = 4;
OutputEstimate estimate_tablet_output(const hybrid::models::DrumTablet& model,
                                      const ParamSet& params);

/// Free bytes for an unprivileged writer (statvfs f_bavail * f_frsize) on the file system of
/// `dir` or of its nearest existing ancestor. The environment variable
/// VIBROCOAT_TEST_FREE_BYTES, when set, is returned instead (tests).
std::uint64_t free_bytes(const std::filesystem::path& dir);

/// Prints the estimate on stderr when it exceeds kReportBytes, and throws InputError (exit 2)
/// naming both numbers when it exceeds free_bytes(dir).
inline constexpr std::uint64_t kReportBytes = 100'000'000;
void check_output_space(const std::filesystem::path& dir, const OutputEstimate& estimate);

/// "1.23 GB" (decimal units).
std::string human_bytes(double bytes);

}  // namespace vibrocoat::app
