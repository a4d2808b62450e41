/// A backend integrates one segment of one mode: from (t0, x0) until the first guard of the mode
/// fires or t_stop is reached, reporting dense samples on the way. The problem (HybridSystem),
/// the backend (how it is integrated) and the run (Simulator) are kept apart.
#pragma once
#include <functional>
#include <string>

#include "hybrid/hybrid_system.hpp"

namespace vibrocoat::hybrid {

struct SegmentResult {
  double t = 0.0;  // where the segment ended (local time)
  Vec x;           // state there
  int guard = -1;  // index of the guard that fired (priority rule applied), -1: reached t_stop
};

/// Dense output: the simulator's grid of sample times tau = k * dt (local time).
struct SampleGrid {
  double dt = 0.0;  // 0: no samples
  /// First grid time strictly after t.
  double next_after(double t) const;
};
using SampleSink = std::function<void(double t, const Vec& x)>;

/// Work counters of a backend, summed over segments.
struct BackendStats {
  long steps = 0, rhs_evals = 0, guard_evals = 0, segments = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  /// Method and accuracy settings, recorded with every result.
  virtual std::string description() const = 0;
  virtual SegmentResult advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                                const Vec& p, double t_stop, const SampleGrid& grid,
                                const SampleSink& sink) = 0;
  const BackendStats& stats() const { return stats_; }
  void reset_stats() { stats_ = {}; }

 protected:
  BackendStats stats_;
};

}  // namespace vibrocoat::hybrid
