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
  double omega_circ = 0;             // rad/s, definition A
  double omega_circ_normalized = 0;  // omega_circ / sqrt(g/R)
};

TabletRun run_tablet(const DrumTablet& model, Backend& backend, double psi0, double t_end,
                     const SimulatorOptions& options = {});

}  // namespace vibrocoat::hybrid::models
