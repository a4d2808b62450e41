#include "hybrid/time_guard_locator.hpp"

#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vibrocoat::hybrid {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

bool fires(Crossing dir, double left, double right) {
  switch (dir) {
    case Crossing::Falling: return left > 0 && right <= 0;
    case Crossing::Rising: return left < 0 && right >= 0;
    case Crossing::Either: return (left > 0 && right <= 0) || (left < 0 && right >= 0);
  }
  return false;
}

// Root of f on [a, b] (f(a), f(b) of opposite sign or zero at b) to a bracket of a few ulps;
// returns the end of the final bracket on b's side, i.e. past the crossing.
template <class F>
double refine(F&& f, double a, double b, double fa, double fb) {
  if (fb == 0) {
    // The exact zero may extend left of b; that is still a valid crossing point.
    return b;
  }
  std::uintmax_t iters = 200;
  auto tol = [](double lo, double hi) { return hi - lo <= 4 * kEps * std::max(std::fabs(hi), 1e-300); };
  const auto r = boost::math::tools::toms748_solve(f, a, b, fa, fb, tol, iters);
  const double flo = f(r.first);
  // Past the crossing: the end whose sign differs from f(a) (or is zero).
  return (flo == 0 || std::signbit(flo) != std::signbit(fa)) ? r.first : r.second;
}

}  // namespace

double SampleGrid::next_after(double t) const {
  if (dt <= 0) return std::numeric_limits<double>::infinity();
  double k = std::floor(t / dt) + 1;
  double s = k * dt;
  if (s <= t) s = (k + 1) * dt;
  return s;
}

SegmentResult locate_first_guard(const HybridSystem& sys, int mode, const Vec& p, double t0,
                                 double t_stop, const StateOfTime& state_at,
                                 const SampleGrid& grid, const SampleSink& sink,
                                 BackendStats& stats) {
  const auto& specs = sys.guards(mode, p);
  const int n = static_cast<int>(specs.size());
  double h = std::min(sys.sample_step(mode), t_stop - t0);
  if (!(h > 0)) h = t_stop - t0;
  ++stats.segments;

  // A guard must pass zero by more than its round-off level to fire: it is shifted by
  // 16 ulps of its scale toward the side it fires from (a bias in time of that over its rate,
  // ~1e-16 s here), so a guard that only touches zero never fires on noise.
  Vec shift(n);
  for (int i = 0; i < n; ++i) {
    const double touch = 16 * kEps * specs[i].scale;
    shift[i] = specs[i].direction == Crossing::Falling ? touch
               : specs[i].direction == Crossing::Rising ? -touch
                                                         : 0.0;
  }
  Vec x;
  Vec ga(n), gb(n), ra(n), rb(n), gtmp(n), rtmp(n);
  auto eval = [&](double t, Vec& g, Vec& r) {
    state_at(t, x);
    if (n == 0) return;
    sys.guard_values(mode, t, x.data(), p, g.data());
    g += shift;
    sys.guard_rates(mode, t, x.data(), p, r.data());
    ++stats.guard_evals;
  };
  auto guard_at = [&](int i, double t) {
    state_at(t, x);
    sys.guard_values(mode, t, x.data(), p, gtmp.data());
    ++stats.guard_evals;
    return gtmp[i] + shift[i];
  };
  auto rate_at = [&](int i, double t) {
    state_at(t, x);
    sys.guard_rates(mode, t, x.data(), p, rtmp.data());
    ++stats.guard_evals;
    return rtmp[i];
  };

  double a = t0;
  eval(a, ga, ra);
  // A guard that starts at zero is armed on the side it leaves to (the sign of its rate); its
  // first bracket then starts at its extremum, never at t0 itself.
  std::vector<bool> armed(n), from_zero(n);
  for (int i = 0; i < n; ++i) {
    from_zero[i] = ga[i] == 0 && ra[i] != 0;
    armed[i] = ga[i] != 0 || from_zero[i];
  }

  double next_sample = grid.next_after(t0);
  for (;;) {
    ++stats.steps;
    const double b = std::min(a + h, t_stop);
    eval(b, gb, rb);
    double best_t = std::numeric_limits<double>::infinity();
    int best = -1;
    const double tie = 8 * kEps * std::max(std::fabs(b), h);
    for (int i = 0; i < n; ++i) {
      if (!armed[i]) {
        armed[i] = gb[i] != 0;  // armed once it has left zero; it cannot fire on this step
        continue;
      }
      const Crossing dir = specs[i].direction;
      double lo = a, hi = b, flo = ga[i], fhi = gb[i];
      bool bracketed = fires(dir, flo, fhi);
      if (from_zero[i]) {
        from_zero[i] = false;
        bracketed = false;
        if (fires(dir, ra[i], fhi) && std::signbit(ra[i]) != std::signbit(rb[i])) {
          auto rate = [&](double t) { return rate_at(i, t); };
          lo = refine(rate, a, b, ra[i], rb[i]);
          flo = guard_at(i, lo);
          bracketed = fires(dir, flo, fhi);
        }
        if (!bracketed) continue;
      }
      if (!bracketed && flo != 0 && fhi != 0 && std::signbit(flo) == std::signbit(fhi)) {
        // Same sign at both ends: look for a dip through zero at an extremum of the guard.
        const bool can_dip = (flo > 0 && dir != Crossing::Rising && ra[i] < 0 && rb[i] > 0) ||
                             (flo < 0 && dir != Crossing::Falling && ra[i] > 0 && rb[i] < 0);
        if (can_dip) {
          auto rate = [&](double t) { return rate_at(i, t); };
          const double tm = refine(rate, a, b, ra[i], rb[i]);
          const double gm = guard_at(i, tm);
          if (fires(dir, flo, gm) && gm != 0) {
            hi = tm;
            fhi = gm;
            bracketed = true;
          }
        }
      }
      if (!bracketed) continue;
      auto g = [&](double t) { return guard_at(i, t); };
      const double root = refine(g, lo, hi, flo, fhi);
      if (root < best_t - tie) {
        best_t = root;
        best = i;
      }
    }
    const double end = best >= 0 ? best_t : b;
    while (next_sample <= end) {
      state_at(next_sample, x);
      sink(next_sample, x);
      next_sample = grid.next_after(next_sample);
    }
    if (best >= 0) {
      state_at(best_t, x);
      return {best_t, x, best};
    }
    if (b >= t_stop) {
      state_at(t_stop, x);
      return {t_stop, x, -1};
    }
    a = b;
    std::swap(ga, gb);
    std::swap(ra, rb);
  }
}

}  // namespace vibrocoat::hybrid
