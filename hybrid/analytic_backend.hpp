/// The analytic backend: modes with a closed-form flow (a parabola) and zero-dimensional modes
/// are evaluated exactly and their guards located by scalar root finding (hybrid/event_isolation.hpp);
/// modes without one (the tablet's slide) are integrated by an owned CVODE instance, which the
/// description says. It is the reference the other backends are checked against.
#pragma once
#include "hybrid/cvode/cvode_backend.hpp"

namespace vibrocoat::hybrid {

class AnalyticBackend : public Backend {
 public:
  explicit AnalyticBackend(CvodeOptions ode_options = {});
  std::string name() const override { return "analytic"; }
  std::string description() const override;
  SegmentResult advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                        const Vec& p, double t_stop, const SampleGrid& grid,
                        const SampleSink& sink) override;

 private:
  CvodeBackend ode_;
  GuardWatch watch_;
};

}  // namespace vibrocoat::hybrid
