#include "hybrid/odeint/odeint_backend.hpp"

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include "hybrid/event_isolation.hpp"

namespace vibrocoat::hybrid {
namespace {

namespace ode = boost::numeric::odeint;
using Dopri5 = ode::runge_kutta_dopri5<Vec, double, Vec, double, ode::vector_space_algebra>;
using DenseStepper = decltype(ode::make_dense_output(1.0, 1.0, 1.0, Dopri5()));

}  // namespace

struct OdeintBackend::Stepper {
  Stepper(double atol, double rtol, double max_dt)
      : dense(ode::make_dense_output(atol, rtol, max_dt, Dopri5())) {}
  DenseStepper dense;
  Vec x_end, x_probe;  // scratch states, sized once
};

OdeintBackend::OdeintBackend(OdeintOptions options) : options_(options) {}

OdeintBackend::~OdeintBackend() = default;

std::string OdeintBackend::description() const {
  return fmt::format("Boost.Odeint dense-output Dormand-Prince 5(4), guards sampled and refined by "
                     "Newton (with rates) or TOMS 748 on the dense output, rtol={:g}, atol={:g}",
                     options_.rtol, options_.atol);
}

OdeintBackend::Stepper& OdeintBackend::stepper_for(int dim, double max_step) {
  auto& slot = steppers_[{dim, max_step}];
  // Odeint reads max_dt = 0 as "no limit".
  if (!slot) slot = std::make_unique<Stepper>(options_.atol, options_.rtol,
                                              std::isfinite(max_step) ? max_step : 0.0);
  return *slot;
}

SegmentResult OdeintBackend::advance(const HybridSystem& sys, int mode, double t0,
                                     const Vec& x0, const Vec& p, double t_stop,
                                     const SampleGrid& grid, const SampleSink& sink) {
  const int dim = sys.dimension(mode);
  if (dim == 0) {
    // Nothing to integrate: the guards are functions of time.
    return locate_first_guard(watch_, sys, mode, p, t0, t_stop, [](double, Vec& x) { x.resize(0); },
                              grid, sink, stats_);
  }
  const double hmax = sys.max_step(mode);
  Stepper& s = stepper_for(dim, hmax);
  DenseStepper& dense = s.dense;
  ++stats_.segments;

  auto rhs = [&](const Vec& x, Vec& dxdt, double t) {
    ++stats_.rhs_evals;
    sys.vector_field(mode, t, x.data(), p, dxdt.data());
  };
  // First trial step: a fraction of the guard sample spacing (or of the segment) that shrinks
  // with the tolerance like the method's error (h ~ rtol^(1/5)); rejected steps correct it.
  const double span = t_stop - t0;
  const double h_scale = std::min({hmax, sys.sample_step(mode), span});
  dense.initialize(x0, t0, h_scale * std::min(1.0, 0.1 * std::pow(options_.rtol, 0.2)));

  auto dense_at = [&](double t, Vec& x) { dense.calc_state(t, x); };
  watch_.begin(sys, mode, p, t0, x0, stats_);
  double a = t0;
  double next_sample = grid.next_after(t0);
  for (long k = 0;; ++k) {
    if (k >= options_.max_steps)
      throw NumericalError(fmt::format("odeint: more than {} steps in mode {} (t = {:.12g} s)",
                                       options_.max_steps, sys.mode_name(mode), a), a);
    double tb = 0;
    try {
      tb = dense.do_step(rhs).second;
    } catch (const ode::step_adjustment_error& e) {
      throw NumericalError(fmt::format("odeint: step size control failed in mode {} at t = "
                                       "{:.12g} s: {}", sys.mode_name(mode), a, e.what()), a);
    }
    ++stats_.steps;
    const double b = std::min(tb, t_stop);
    const GuardHit hit = watch_.watch(b, dense_at);
    const double end = hit.guard >= 0 ? hit.t : b;
    for (; next_sample <= end; next_sample = grid.next_after(next_sample)) {
      dense.calc_state(next_sample, s.x_probe);
      sink(next_sample, s.x_probe);
    }
    if (hit.guard >= 0) {
      dense.calc_state(hit.t, s.x_probe);
      return {hit.t, s.x_probe, hit.guard};
    }
    if (b >= t_stop) {
      if (b == tb) s.x_end = dense.current_state();
      else dense.calc_state(b, s.x_end);
      return {t_stop, s.x_end, -1};
    }
    a = b;
  }
}

}  // namespace vibrocoat::hybrid
