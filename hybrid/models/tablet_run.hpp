/// One single-tablet run in the conventions of MODEL.md: start at relative rest at psi0 with the
/// drum level at t = 0, run to t_end, and the angular circulation speed by definition A,
/// omega_circ = (psi(t_end) - psi(0)) / t_end.
#pragma once
#include "hybrid/backend.hpp"
#include "hybrid/event_log.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/simulator.hpp"

namespace vibrocoat::hybrid::models {

struct TabletRun {
  Trajectory trajectory;
  double psi0 = 0, psi_end = 0, t_end = 0;
  double t_reached = 0;              // t_end, or the time of the event a stop predicate ended at
  double omega_circ = 0;             // rad/s, definition A (over t_reached)
  double omega_circ_normalized = 0;  // omega_circ / sqrt(g/R)
};

/// `stop` may end the run after any event (Simulator::run); psi_end is then the state there.
TabletRun run_tablet(const DrumTablet& model, Backend& backend, double psi0, double t_end,
                     const SimulatorOptions& options = {}, const StopPredicate& stop = {});

}  // namespace vibrocoat::hybrid::models
