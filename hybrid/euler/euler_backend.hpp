/// The `euler` backend: the article's own scheme as the baseline of the work-precision study
/// (MODEL.md, "The article integrated with semi-implicit Euler, dt = 1e-4 s, and checked impacts
/// only at step ends").
///
///  - Fixed step dt on the grid t0 + k dt of each segment; a segment starts where the previous
///    one ended, at a step end, so the run stays on one grid from t = 0 (the last step of the run
///    is shortened to land on t_stop).
///  - Semi-implicit (symplectic) Euler as a backward Gauss-Seidel sweep over the state: the
///    components are updated from the last to the first, each from the vector field evaluated
///    with the components already updated in this step. The models list positions before
///    velocities, so for (psi, dpsi/dt) this is exactly "velocity first, then the position with
///    the new velocity"; for the flight's freely falling frame (z, w, s) it updates s and w, then
///    z with the new w (uniform motion, which any Euler step integrates exactly). It costs one
///    vector-field evaluation per component and step.
///  - Events only at step ends, no root refinement: a guard fires at the first step end at which
///    it has crossed zero in its direction (armed as in hybrid_system.hpp: non-zero at the segment
///    start, or once it has left zero). The event time is that step end and the state is the
///    step's; several guards crossed in the same step go to the one listed first. Zero-dimensional
///    modes (rest) are checked the same way, on the same dt grid, with the locator's round-off
///    rule (a guard must pass zero by more than 16 ulps of its `scale`).
///  - Dense samples between step ends are linear interpolations of the two step-end states.
/// The error is first order in dt, from the integration and from the event delay (up to dt).
#pragma once
#include "hybrid/backend.hpp"

namespace vibrocoat::hybrid {

struct EulerOptions {
  double dt = 1e-4;  // s
};

class EulerBackend : public Backend {
 public:
  explicit EulerBackend(EulerOptions options = {});
  std::string name() const override { return "euler"; }
  std::string description() const override;
  SegmentResult advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                        const Vec& p, double t_stop, const SampleGrid& grid,
                        const SampleSink& sink) override;
  const EulerOptions& options() const { return options_; }

 private:
  EulerOptions options_;
  Vec dxdt_, x_prev_, x_sample_;  // scratch, reused across steps
};

}  // namespace vibrocoat::hybrid
