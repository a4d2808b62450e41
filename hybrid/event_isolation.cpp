#include "hybrid/event_isolation.hpp"

#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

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
  if (fb == 0) return b;  // the exact zero may extend left of b; still a valid crossing point
  std::uintmax_t iters = 200;
  auto tol = [](double lo, double hi) {
    return hi - lo <= 4 * kEps * std::max(std::fabs(hi), 1e-300);
  };
  // The last evaluations, so the sign at the final bracket's end is looked up, not recomputed.
  constexpr int kMemo = 8;
  double memo_t[kMemo], memo_f[kMemo];
  int count = 0;
  auto remembered = [&](double t) {
    const double v = f(t);
    memo_t[count % kMemo] = t;
    memo_f[count % kMemo] = v;
    ++count;
    return v;
  };
  const auto r = boost::math::tools::toms748_solve(remembered, a, b, fa, fb, tol, iters);
  double flo = r.first == a ? fa : std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < std::min(count, kMemo) && std::isnan(flo); ++k)
    if (memo_t[k] == r.first) flo = memo_f[k];
  if (std::isnan(flo)) flo = f(r.first);
  return (flo == 0 || std::signbit(flo) != std::signbit(fa)) ? r.first : r.second;
}

// Root in (0, 1) of the cubic Hermite interpolant of values fa, fb and slopes da, db (per unit
// of s) at s = 0, 1, fa and fb of opposite sign: a start for Newton's method accurate to the
// fourth power of the interval. Pure arithmetic: safeguarded Newton on the cubic.
double hermite_root(double fa, double fb, double da, double db) {
  auto cubic = [&](double s, double& slope) {
    const double s2 = s * s, s3 = s2 * s;
    slope = (6 * s2 - 6 * s) * fa + (3 * s2 - 4 * s + 1) * da + (6 * s - 6 * s2) * fb +
            (3 * s2 - 2 * s) * db;
    return (2 * s3 - 3 * s2 + 1) * fa + (s3 - 2 * s2 + s) * da + (3 * s2 - 2 * s3) * fb +
           (s3 - s2) * db;
  };
  double lo = 0, hi = 1, s = fa / (fa - fb);
  for (int k = 0; k < 30; ++k) {
    double slope = 0;
    const double v = cubic(s, slope);
    if (v == 0) return s;
    (std::signbit(v) == std::signbit(fa) ? lo : hi) = s;
    const double next = s - v / slope;
    if (std::fabs(next - s) < 1e-9) return next;  // far below the interpolant's own error
    s = next > lo && next < hi ? next : 0.5 * (lo + hi);
  }
  return s;
}

// The same as refine() where the function's rate is known with its value (f_and_rate(t, rate)
// returns the value): Newton's method inside the shrinking bracket, started at the Hermite
// interpolant's root, a bisection whenever an iterate would leave the bracket or its step is
// not at least halved (Numerical Recipes' rtsafe), and a last step of at least half the final
// width across a converged iterate, so the bracket closes.
template <class F>
double refine_with_rates(F&& f_and_rate, double a, double b, double fa, double fb, double ra,
                         double rb) {
  if (fb == 0) return b;
  double lo = a, hi = b;
  auto narrow = [](double l, double h) { return h - l <= 4 * kEps * std::max(std::fabs(h), 1e-300); };
  const double h = b - a;
  double t = a + h * std::clamp(hermite_root(fa, fb, ra * h, rb * h), 0.0, 1.0);
  if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
  double step_before = h;
  for (int k = 0; k < 200 && !narrow(lo, hi); ++k) {
    double rate = 0;
    const double v = f_and_rate(t, rate);
    if (v == 0) return t;  // an exact zero is past the crossing (as fb == 0 above)
    (std::signbit(v) == std::signbit(fa) ? lo : hi) = t;
    if (narrow(lo, hi)) break;
    const double close = 2 * kEps * std::max(std::fabs(t), 1e-300);
    double next = rate != 0 ? t - v / rate : std::numeric_limits<double>::quiet_NaN();
    const bool converged = std::fabs(next - t) < close;
    if (converged) next = t == hi ? t - close : t + close;  // toward the root
    if (!(next > lo && next < hi) || (!converged && std::fabs(next - t) > 0.5 * step_before))
      next = 0.5 * (lo + hi);
    step_before = std::fabs(next - t);
    t = next;
  }
  return hi;
}

}  // namespace

double SampleGrid::next_after(double t) const {
  if (dt <= 0) return std::numeric_limits<double>::infinity();
  double k = std::floor(t / dt) + 1;
  double s = k * dt;
  if (s <= t) s = (k + 1) * dt;
  return s;
}

void GuardWatch::begin(const HybridSystem& sys, int mode, const Vec& p, double t0,
                       const Vec& x0, BackendStats& stats) {
  sys_ = &sys;
  mode_ = mode;
  p_ = &p;
  specs_ = &sys.guards(mode, p);
  stats_ = &stats;
  n_ = static_cast<int>(specs_->size());
  rates_ = sys.has_guard_rates(mode);
  h_ = sys.sample_step(mode);
  if (!(h_ > 0)) h_ = std::numeric_limits<double>::infinity();
  a_ = t0;
  const auto dim = static_cast<size_t>(x0.size());
  if (states_.size() <= dim) states_.resize(dim + 1);
  x_ = &states_[dim];
  *x_ = x0;
  const size_t n = static_cast<size_t>(n_);
  buf_.resize(13 * n);
  double* b = buf_.data();
  for (double** v : {&shift_, &ga_, &gb_, &ra_, &rb_, &sa_, &sb_, &ma_, &mb_, &gtmp_, &rtmp_,
                     &stmp_, &mtmp_}) {
    *v = b;
    b += n;
  }
  armed_.resize(n);
  from_zero_.resize(n);
  // A guard must pass zero by more than its round-off level to fire: shifted by 16 ulps of its
  // scale toward the side it fires from, it never fires on noise when it only touches zero.
  for (int i = 0; i < n_; ++i) {
    const GuardSpec& spec = (*specs_)[i];
    const double touch = 16 * kEps * spec.scale;
    shift_[i] = spec.direction == Crossing::Falling ? touch
                : spec.direction == Crossing::Rising ? -touch
                                                      : 0.0;
  }
  spans_a_ = spans_b_ = false;
  if (n_ == 0) return;
  if (!rates_) std::fill(ra_, ra_ + n_, 0.0);
  spans_a_ = evaluate(t0, [](double, Vec&) {}, ga_, ra_, sa_, ma_);  // x_ is x0 already
  for (int i = 0; i < n_; ++i) {
    from_zero_[i] = ga_[i] == 0 && ra_[i] != 0;
    armed_[i] = ga_[i] != 0 || from_zero_[i];
  }
}

bool GuardWatch::evaluate(double t, const StateOfTime& state_at, double* g, double* r,
                          double* span, double* monotone) {
  state_at(t, *x_);
  bool spans = false;
  if (rates_)
    spans = sys_->guard_values_rates_spans(mode_, t, x_->data(), *p_, shift_, g, r, span, monotone);
  else sys_->guard_values(mode_, t, x_->data(), *p_, g);
  for (int i = 0; i < n_; ++i) g[i] += shift_[i];
  ++stats_->guard_evals;
  return spans;
}

double GuardWatch::next_sample(double b) const {
  double span = spans_a_ ? std::numeric_limits<double>::infinity() : 0.0;
  for (int i = 0; i < n_ && spans_a_; ++i)
    span = armed_[i] && !from_zero_[i] ? std::min(span, sa_[i]) : 0.0;
  if (span >= h_) return std::min(a_ + span, b);
  if (b - a_ <= h_) return b;  // a backend's step shorter than a sample: its end costs least
  // Within a sample step of a possible crossing: land a tenth past the earliest crossing that
  // the guards heading for zero predict by linear extrapolation, so the bracket that follows is
  // tight (Newton then needs fewer evaluations); never past h_, never short of the span.
  double ahead = h_;
  for (int i = 0; i < n_; ++i)
    if (armed_[i] && !from_zero_[i] && ra_[i] != 0 && std::signbit(ra_[i]) != std::signbit(ga_[i]))
      ahead = std::min(ahead, -1.1 * ga_[i] / ra_[i]);
  return a_ + std::max(span, ahead);
}

GuardHit GuardWatch::watch(double b, const StateOfTime& state_at) {
  while (a_ < b) {
    const GuardHit hit = piece(next_sample(b), state_at);
    if (hit.guard >= 0) return hit;
  }
  return {};
}

// One sample interval (a_, b]: brackets and refines every armed guard, keeps the earliest.
GuardHit GuardWatch::piece(double b, const StateOfTime& state_at) {
  const double a = a_;
  if (n_ == 0) {
    a_ = b;
    return {};
  }
  spans_b_ = evaluate(b, state_at, gb_, rb_, sb_, mb_);
  auto guard_at = [&](int i, double t) {
    state_at(t, *x_);
    sys_->guard_values(mode_, t, x_->data(), *p_, gtmp_);
    ++stats_->guard_evals;
    return gtmp_[i] + shift_[i];
  };
  auto guard_and_rate_at = [&](int i, double t, double& rate) {
    state_at(t, *x_);
    sys_->guard_values_and_rates(mode_, t, x_->data(), *p_, gtmp_, rtmp_);
    ++stats_->guard_evals;
    rate = rtmp_[i];
    return gtmp_[i] + shift_[i];
  };
  auto rate_at = [&](int i, double t) {
    state_at(t, *x_);
    sys_->guard_rates(mode_, t, x_->data(), *p_, rtmp_);
    ++stats_->guard_evals;
    return rtmp_[i];
  };
  GuardHit best{-1, std::numeric_limits<double>::infinity()};
  const double tie = 8 * kEps * std::max(std::fabs(b), b - a);
  for (int i = 0; i < n_; ++i) {
    if (!armed_[i]) {
      armed_[i] = gb_[i] != 0;  // armed once it has left zero; it cannot fire on this interval
      continue;
    }
    const Crossing dir = (*specs_)[i].direction;
    double lo = a, hi = b, flo = ga_[i], fhi = gb_[i], rlo = ra_[i], rhi = rb_[i];
    bool bracketed = fires(dir, flo, fhi);
    if (from_zero_[i]) {
      // Started at zero: the first bracket starts at the guard's extremum, never at t0.
      from_zero_[i] = false;
      bracketed = false;
      if (fires(dir, ra_[i], fhi) && std::signbit(ra_[i]) != std::signbit(rb_[i])) {
        lo = refine([&](double t) { return rate_at(i, t); }, a, b, ra_[i], rb_[i]);
        flo = guard_at(i, lo);
        rlo = 0;  // at the extremum
        bracketed = fires(dir, flo, fhi);
      }
      if (!bracketed) continue;
    }
    const bool kept = spans_a_ && sa_[i] >= b - a;  // proven free of sign changes on [a, b]
    if (!bracketed && !kept && rates_ && flo != 0 && fhi != 0 &&
        std::signbit(flo) == std::signbit(fhi)) {
      // Same sign at both ends: look for a dip through zero at an extremum of the guard.
      const bool can_dip = (flo > 0 && dir != Crossing::Rising && ra_[i] < 0 && rb_[i] > 0) ||
                           (flo < 0 && dir != Crossing::Falling && ra_[i] > 0 && rb_[i] < 0);
      if (can_dip) {
        const double tm = refine([&](double t) { return rate_at(i, t); }, a, b, ra_[i], rb_[i]);
        const double gm = guard_at(i, tm);
        if (fires(dir, flo, gm) && gm != 0) {
          hi = tm;
          fhi = gm;
          rhi = 0;  // at the extremum
          bracketed = true;
        }
      }
    }
    if (!bracketed) continue;
    double root =
        rates_ ? refine_with_rates([&](double t, double& rate) { return guard_and_rate_at(i, t, rate); },
                                   lo, hi, flo, fhi, rlo, rhi)
               : refine([&](double t) { return guard_at(i, t); }, lo, hi, flo, fhi);
    if (rates_ && spans_a_ && lo == a && sa_[i] < root - a && !(ma_[i] >= root - a))
      root = earliest_crossing(i, root, guard_and_rate_at, state_at);
    if (root < best.t - tie) best = {i, root};  // listed first wins a tie
  }
  if (best.guard >= 0) return best;
  a_ = b;
  std::swap(ga_, gb_);
  std::swap(ra_, rb_);
  std::swap(sa_, sb_);
  std::swap(ma_, mb_);
  spans_a_ = spans_b_;
  return {};
}

template <class GuardAndRate>
double GuardWatch::earliest_crossing(int i, double root, const GuardAndRate& guard_and_rate_at,
                                     const StateOfTime& state_at) {
  constexpr int kMaxSteps = 64;
  const Crossing dir = (*specs_)[i].direction;
  const double side = ga_[i];
  auto value_and_rate = [&](double t, double& rate) { return guard_and_rate_at(i, t, rate); };
  double t = a_, g = ga_[i], r = ra_[i], span = sa_[i];
  // Certified up to a millionth of the interval before root (a pair of crossings closer to root
  // than that is the same touch); a span this short means the proven stretch has closed in on a
  // zero of the guard (or a tangency) before root.
  const double tol = std::max(8 * kEps * std::fabs(root), 1e-6 * (root - a_));
  for (int k = 0; k < kMaxSteps; ++k) {
    if (t + span >= root - tol) return root;  // no sign change on [a_, root - tol]: root is first
    double next = t + span;
    if (span <= tol) {
      // Stalled next to a zero before root, or a span that claims nothing (0: e.g. a flight too
      // fast for the gap's look-ahead): a Newton step, doubled until it lands past a zero or
      // beyond where the guard turns back, brackets a crossing if there is one (a bracketed
      // crossing is real; a pair stepped over there is not excluded).
      double step = r != 0 && std::signbit(r) != std::signbit(g) ? -g / r : tol;
      for (int d = 0; d < 8; ++d, step *= 2) {
        next = std::min(t + std::max(step, tol), root);
        double rn = 0;
        const double gn = guard_and_rate_at(i, next, rn);
        if (fires(dir, side, gn))
          return refine_with_rates(value_and_rate, t, next, g, gn, r, rn);
        if (std::signbit(rn) == std::signbit(gn) || next == root) break;  // turned back: no crossing
      }
    }
    const bool spans = evaluate(next, state_at, gtmp_, rtmp_, stmp_, mtmp_);
    const double gn = gtmp_[i];
    if (fires(dir, side, gn))  // a span is a proof, but round-off at its end is not
      return refine_with_rates(value_and_rate, t, next, g, gn, r, rtmp_[i]);
    if (!spans) return root;  // the march needs the spans all the way
    if (mtmp_[i] >= root - next) return root;  // one crossing at most on [next, root]: root
    t = next;
    g = gn;
    r = rtmp_[i];
    span = stmp_[i];
  }
  return root;  // not certified within kMaxSteps (a guard grazing zero): the refined root
}

SegmentResult locate_first_guard(GuardWatch& watch, const HybridSystem& sys, int mode,
                                 const Vec& p, double t0, double t_stop,
                                 const StateOfTime& state_at, const SampleGrid& grid,
                                 const SampleSink& sink, BackendStats& stats) {
  ++stats.segments;
  ++stats.steps;
  Vec x;
  state_at(t0, x);
  watch.begin(sys, mode, p, t0, x, stats);
  const GuardHit hit = watch.watch(t_stop, state_at);
  const double end = hit.guard >= 0 ? hit.t : t_stop;
  for (double s = grid.next_after(t0); s <= end; s = grid.next_after(s)) {
    state_at(s, x);
    sink(s, x);
  }
  state_at(end, x);
  return {end, std::move(x), hit.guard};
}

}  // namespace vibrocoat::hybrid
