/// The Boost.Odeint backend: Dormand-Prince 5(4) with dense output (odeint's
/// `make_dense_output(atol, rtol, max_step, runge_kutta_dopri5<Eigen::VectorXd>)`), stepped one
/// accepted step at a time. Odeint has no events: each accepted step's interval is handed with its
/// dense output (`calc_state`, the 4th-order continuous extension) to the event-isolation layer
/// (hybrid/event_isolation.hpp), which samples, arms, dip-tests, prioritises and refines the
/// guards. Steps are as long as the tolerance allows (capped only by the mode's max_step).
/// Zero-dimensional modes integrate nothing: their guards are located as functions of time by
/// the same layer, exactly as the cvode backend does.
#pragma once
#include <map>
#include <memory>
#include <utility>

#include "hybrid/backend.hpp"
#include "hybrid/event_isolation.hpp"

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
  GuardWatch watch_;
};

}  // namespace vibrocoat::hybrid
