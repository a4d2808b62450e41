/// The Boost.Odeint backend: Dormand-Prince 5(4) with dense output (odeint's
/// `make_dense_output(atol, rtol, max_step, runge_kutta_dopri5<Eigen::VectorXd>)`), stepped one
/// accepted step at a time. Odeint has no events: after each step the mode's guards are
/// evaluated at the step end; a guard that crossed zero in its direction (and was armed: non-zero
/// at the segment start, or armed once it has left zero, hybrid_system.hpp) is bracketed on the
/// step's dense output (`calc_state`, the 4th-order continuous extension) and refined with
/// Boost.Math's TOMS 748 to a bracket of a few ulps. The earliest root wins; roots within a few
/// ulps of each other go to the guard listed first (the priority rule). As cvode and the time
/// locator, the returned time is the bracket end past the crossing.
///
/// Steps are capped at the mode's `max_step` (the guards are sampled at least that often, so a
/// guard that dips through zero and back needs a dip longer than that to be seen, as with CVODE).
/// Zero-dimensional modes integrate nothing: their guards are located by time_guard_locator,
/// exactly as the cvode backend does.
#pragma once
#include <map>
#include <memory>
#include <utility>

#include "hybrid/backend.hpp"

namespace vibrocoat::hybrid {

struct OdeintOptions {
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps = 1'000'000;  // per segment
};

class OdeintBackend : public Backend {
 public:
  explicit OdeintBackend(OdeintOptions options = {});
  ~OdeintBackend() override;
  std::string name() const override { return "odeint"; }
  std::string description() const override;
  SegmentResult advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                        const Vec& p, double t_stop, const SampleGrid& grid,
                        const SampleSink& sink) override;
  const OdeintOptions& options() const { return options_; }

 private:
  // Odeint's resizer sizes a stepper once, so there is one stepper per (dimension, max step),
  // reused across segments.
  struct Stepper;
  Stepper& stepper_for(int dim, double max_step);

  OdeintOptions options_;
  std::map<std::pair<int, double>, std::unique_ptr<Stepper>> steppers_;
};

}  // namespace vibrocoat::hybrid
