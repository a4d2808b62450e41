/// Simulated time kept as whole forcing periods plus a local time, so that phases stay exact
/// over 1e5 cycles and more (MODEL.md hard case 7): a system that is T-periodic in t only ever
/// sees the local time `tau`, which the simulator keeps in [0, T) at each event.
#pragma once
#include <cmath>
#include <cstdint>

namespace vibrocoat::hybrid {

struct TimePoint {
  std::int64_t cycles = 0;  // whole periods before the local time origin
  double tau = 0.0;         // local time since cycles * T (s)

  /// Absolute time in seconds (for output; do not feed back into periodic functions).
  double seconds(double period) const { return static_cast<double>(cycles) * period + tau; }

  /// Moves whole periods from tau into cycles so that 0 <= tau < period.
  TimePoint rebased(double period) const {
    if (period <= 0) return *this;
    const double k = std::floor(tau / period);
    TimePoint r{cycles + static_cast<std::int64_t>(k), tau - k * period};
    if (r.tau >= period) { r.tau -= period; ++r.cycles; }  // round-off at the top edge
    if (r.tau < 0) { r.tau += period; --r.cycles; }
    return r;
  }

  /// The same instant expressed with `cycles` as origin.
  double tau_from(std::int64_t origin_cycles, double period) const {
    return tau + static_cast<double>(cycles - origin_cycles) * period;
  }

  static TimePoint from_seconds(double t, double period) {
    if (period <= 0) return {0, t};
    return TimePoint{0, t}.rebased(period);
  }
};

}  // namespace vibrocoat::hybrid
