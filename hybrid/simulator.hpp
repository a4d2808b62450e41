/// Runs a HybridSystem with a Backend from a start state to t_end (or until a stop predicate on
/// the events says so), applying resets and keeping time as cycles + local time.
///
/// Zeno guard: if `zeno_events` events fall within `zeno_window` seconds the run fails with a
/// NumericalError, unless the system's own policy (in its resets) has ended the sequence first.
#pragma once
#include <functional>

#include "hybrid/backend.hpp"
#include "hybrid/event_log.hpp"

namespace vibrocoat::hybrid {

/// Receives a run as it happens, in the simulator's order: each event when it is logged and each
/// dense sample when the backend reports it (a segment's samples come before the event that ends
/// it). Events carry their states (x/p before and after) whatever keep_states says.
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  virtual void event(const EventRecord& e) = 0;
  /// A dense sample at `t` of the segment `segment` (its mode and constants).
  virtual void sample(const TimePoint& t, const Segment& segment, const Vec& x) = 0;
};

struct SimulatorOptions {
  double sample_dt = 0.0;      // dense output spacing (s), 0: none
  long max_events = 50'000'000;
  int zeno_events = 1000;      // this many events ...
  double zeno_window = 1e-6;   // ... within this many seconds is a Zeno failure
  bool keep_states = true;     // store x/p before and after each event
  /// false: the returned Trajectory holds only the final state (no events, segments or samples),
  /// so memory does not grow with t_end; a sink sees the run instead.
  bool keep_trajectory = true;
  TrajectorySink* sink = nullptr;  // not owned; sees every event and sample when set
};

/// Return true to end the run after this event.
using StopPredicate = std::function<bool(const EventRecord&)>;

class Simulator {
 public:
  Simulator(const HybridSystem& system, Backend& backend, SimulatorOptions options = {});

  /// Starts in (mode, x, p) at `start`; the system's admit() first makes that state consistent.
  Trajectory run(int mode, const Vec& x, const Vec& p, TimePoint start, TimePoint t_end,
                 const StopPredicate& stop = {}) const;

  const HybridSystem& system() const { return system_; }
  Backend& backend() const { return backend_; }

 private:
  const HybridSystem& system_;
  Backend& backend_;
  SimulatorOptions options_;
};

}  // namespace vibrocoat::hybrid
