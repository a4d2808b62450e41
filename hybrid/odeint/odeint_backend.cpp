#include "hybrid/odeint/odeint_backend.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include "hybrid/time_guard_locator.hpp"

namespace vibrocoat::hybrid {
namespace {

namespace ode = boost::numeric::odeint;
using Dopri5 = ode::runge_kutta_dopri5<Vec, double, Vec, double, ode::vector_space_algebra>;
using DenseStepper = decltype(ode::make_dense_output(1.0, 1.0, 1.0, Dopri5()));

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Has guard value `before` -> `after` crossed zero in direction `dir`? Reaching zero counts.
bool crossed(Crossing dir, double before, double after) {
  const bool down = before > 0 && after <= 0, up = before < 0 && after >= 0;
  return dir == Crossing::Falling ? down : dir == Crossing::Rising ? up : (down || up);
}

// TOMS 748 on [lo, hi] (g(lo) before the crossing, g(hi) at or past it) down to a bracket of a
// few ulps; the result is the bracket end that is past the crossing.
template <class G>
double root_past_crossing(G&& g, double lo, double hi, double g_lo, double g_hi) {
  if (g_hi == 0) return hi;
  std::uintmax_t max_iter = 200;
  const auto close = [](double l, double h) {
    return h - l <= 4 * kEps * std::max(std::fabs(h), std::numeric_limits<double>::min());
  };
  const auto bracket = boost::math::tools::toms748_solve(g, lo, hi, g_lo, g_hi, close, max_iter);
  const double g_first = g(bracket.first);
  const bool first_is_past = g_first == 0 || std::signbit(g_first) != std::signbit(g_lo);
  return first_is_past ? bracket.first : bracket.second;
}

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
  return fmt::format("Boost.Odeint dense-output Dormand-Prince 5(4), guards bracketed on the "
                     "dense output by TOMS 748, rtol={:g}, atol={:g}",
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
    return locate_first_guard(sys, mode, p, t0, t_stop, [](double, Vec& x) { x.resize(0); },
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
  // First trial step: a fraction of the step cap that shrinks with the tolerance like the
  // method's error (h ~ rtol^(1/5)); rejected steps correct it at once.
  const double span = t_stop - t0;
  const double h_scale = std::isfinite(hmax) ? std::min(hmax, span) : span;
  dense.initialize(x0, t0, h_scale * std::min(1.0, 0.1 * std::pow(options_.rtol, 0.2)));

  const auto& specs = sys.guards(mode, p);
  const int n = static_cast<int>(specs.size());
  Vec g_start(n), g_end(n), g_probe(n);
  if (n) sys.guard_values(mode, t0, x0.data(), p, g_start.data());
  ++stats_.guard_evals;
  std::vector<char> armed(n);
  for (int i = 0; i < n; ++i) armed[i] = g_start[i] != 0;

  auto guard_on_dense = [&](int i, double t) {
    dense.calc_state(t, s.x_probe);
    sys.guard_values(mode, t, s.x_probe.data(), p, g_probe.data());
    ++stats_.guard_evals;
    return g_probe[i];
  };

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
    if (b == tb) s.x_end = dense.current_state();
    else dense.calc_state(b, s.x_end);
    if (n) sys.guard_values(mode, b, s.x_end.data(), p, g_end.data());
    ++stats_.guard_evals;

    double best_t = std::numeric_limits<double>::infinity();
    int best = -1;
    const double tie = 8 * kEps * std::max(std::fabs(b), b - a);
    for (int i = 0; i < n; ++i) {
      if (!armed[i]) {
        armed[i] = g_end[i] != 0;  // armed once it has left zero; it cannot fire on this step
        continue;
      }
      if (!crossed(specs[i].direction, g_start[i], g_end[i])) continue;
      const double root = root_past_crossing([&](double t) { return guard_on_dense(i, t); }, a, b,
                                             g_start[i], g_end[i]);
      if (root < best_t - tie) {  // listed first wins a tie
        best_t = root;
        best = i;
      }
    }
    const double end = best >= 0 ? best_t : b;
    while (next_sample <= end) {
      dense.calc_state(next_sample, s.x_probe);
      sink(next_sample, s.x_probe);
      next_sample = grid.next_after(next_sample);
    }
    if (best >= 0) {
      dense.calc_state(best_t, s.x_probe);
      return {best_t, s.x_probe, best};
    }
    if (b >= t_stop) return {t_stop, s.x_end, -1};
    a = b;
    std::swap(g_start, g_end);
  }
}

}  // namespace vibrocoat::hybrid
