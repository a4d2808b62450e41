#include "hybrid/analytic_backend.hpp"

#include "hybrid/event_isolation.hpp"

namespace vibrocoat::hybrid {

AnalyticBackend::AnalyticBackend(CvodeOptions ode_options) : ode_(ode_options) {}

std::string AnalyticBackend::description() const {
  return "analytic: closed-form rest and flight, guards skipped ahead by proven sign-keeping spans and refined by bracketed Newton to a few ulps; "
         "modes without closed form by " + ode_.description();
}

SegmentResult AnalyticBackend::advance(const HybridSystem& sys, int mode, double t0,
                                       const Vec& x0, const Vec& p, double t_stop,
                                       const SampleGrid& grid, const SampleSink& sink) {
  if (sys.dimension(mode) == 0)
    return locate_first_guard(watch_, sys, mode, p, t0, t_stop, [](double, Vec& x) { x.resize(0); },
                              grid, sink, stats_);
  if (sys.has_exact_flow(mode)) {
    // One captured pointer: the closure fits std::function's small buffer (no allocation).
    const struct Flow {
      const HybridSystem& sys;
      int mode;
      double t0;
      const Vec &x0, &p;
    } flow{sys, mode, t0, x0, p};
    return locate_first_guard(
        watch_, sys, mode, p, t0, t_stop,
        [f = &flow](double t, Vec& x) { f->sys.exact_flow(f->mode, f->t0, f->x0, f->p, t, x); },
        grid, sink, stats_);
  }
  const BackendStats before = ode_.stats();
  SegmentResult r = ode_.advance(sys, mode, t0, x0, p, t_stop, grid, sink);
  const BackendStats& after = ode_.stats();
  stats_.steps += after.steps - before.steps;
  stats_.rhs_evals += after.rhs_evals - before.rhs_evals;
  stats_.guard_evals += after.guard_evals - before.guard_evals;
  stats_.segments += after.segments - before.segments;
  return r;
}

}  // namespace vibrocoat::hybrid
