#include "app/output_space.hpp"

#include <fmt/format.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <stdexcept>

namespace vibrocoat::app {

namespace fs = std::filesystem;

std::string human_bytes(double b) {
  if (b >= 1e12) return fmt::format("{:.3g} TB", b / 1e12);
  if (b >= 1e9) return fmt::format("{:.3g} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.3g} MB", b / 1e6);
  if (b >= 1e3) return fmt::format("{:.3g} kB", b / 1e3);
  return fmt::format("{:.0f} B", b);
}

OutputEstimate estimate_tablet_output(const hybrid::models::DrumTablet& model,
                                      const ParamSet& params) {
  const double periods = params.real("t_end") / model.period();
  const double dense = static_cast<double>(params.integer("samples_per_period"));
  const double bytes = periods * (dense * kDenseRowBytes + kEventsPerPeriod * kEventRowBytes);
  return {static_cast<std::uint64_t>(std::min(bytes, 1.8e19)),
          fmt::format("{:.4g} periods x ({:g} dense rows of ~{:g} B + ~{:g} events of ~{:g} B)",
                      periods, dense, kDenseRowBytes, kEventsPerPeriod, kEventRowBytes)};
}

std::uint64_t free_bytes(const fs::path& dir) {
  if (const char* injected = std::getenv("VIBROCOAT_TEST_FREE_BYTES"))
    return std::strtoull(injected, nullptr, 10);
  fs::path at = fs::absolute(dir);
  std::error_code ec;
  while (!fs::exists(at, ec) && at.has_parent_path() && at != at.parent_path())
    at = at.parent_path();
  struct statvfs st {};
  if (::statvfs(at.c_str(), &st) != 0) return UINT64_MAX;  // unknown: the write reports
  return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
}

void check_output_space(const fs::path& dir, const OutputEstimate& estimate) {
  const std::uint64_t free = free_bytes(dir);
  if (estimate.bytes > free)
    throw InputError(fmt::format(
        "--out {}: the output would need about {} ({} bytes: {}) but its file system has {} "
        "({} bytes) free; shorten t_end or lower samples_per_period (0: no dense output)",
        dir.string(), human_bytes(static_cast<double>(estimate.bytes)), estimate.bytes,
        estimate.basis, human_bytes(static_cast<double>(free)), free));
  if (estimate.bytes > kReportBytes)
    std::cerr << fmt::format("vibrocoat: this run will write about {} ({}) into {} ({} free)\n",
                             human_bytes(static_cast<double>(estimate.bytes)), estimate.basis,
                             dir.string(), human_bytes(static_cast<double>(free)));
}

}  // namespace vibrocoat::app
