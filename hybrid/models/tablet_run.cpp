#include "hybrid/models/tablet_run.hpp"

#include <cmath>

namespace vibrocoat::hybrid::models {

TabletRun run_tablet(const DrumTablet& model, Backend& backend, double psi0, double t_end,
                     const SimulatorOptions& options, const StopPredicate& stop) {
  const double T = model.period();
  Simulator sim(model, backend, options);
  bool stopped = false;
  StopPredicate watched;
  if (stop)
    watched = [&](const EventRecord& e) {
      if (e.kind != kEndEvent && stop(e)) stopped = true;  // the closing record does not stop
      return stopped;
    };
  TabletRun run;
  run.trajectory = sim.run(kRest, Vec(), DrumTablet::rest_constants(psi0), TimePoint{0, 0.0},
                           TimePoint::from_seconds(t_end, T), watched);
  const Trajectory& tr = run.trajectory;
  run.psi0 = psi0;
  run.t_end = t_end;
  run.psi_end = model.position(tr.final_mode, tr.final_t.tau, tr.final_x, tr.final_p).psi;
  run.t_reached = stopped ? tr.final_t.seconds(T) : t_end;
  run.omega_circ = (run.psi_end - psi0) / run.t_reached;
  run.omega_circ_normalized = run.omega_circ / std::sqrt(model.params().g / model.params().R);
  return run;
}

}  // namespace vibrocoat::hybrid::models
