/// The one event-isolation layer every backend with a continuous state uses (the role of Drake's
/// witness functions and SciML's callbacks): a guard's arming, its dip test, the priority rule
/// and root refinement live here, and a backend only supplies the state as a function of time on
/// the interval it has just covered (an exact flow, CVODE's dense output CVodeGetDky, odeint's
/// calc_state).
///
/// Guards are sampled at most the mode's `sample_step` apart, independently of the backend's
/// step, or further where the system proves (guard_values_rates_spans) that no guard changes
/// sign before the next sample; between two samples a root is bracketed either by a sign change
/// or, when the guard dips to the other side and back (a grazing lift-off), by the extremum
/// found as a root of the guard's rate (where the system has guard_rates; skipped where a span
/// covers the interval). Where the system has spans, a root found on a sample interval is
/// certified to be the interval's first: at once where the system proves the guard monotone
/// from the interval's start to the root, else by marching from the start by the spans (and an
/// earlier crossing found on the way is taken; where a span claims nothing, Newton probes stand
/// in for it); without spans two extrema of one guard within one sample can still
/// hide a pair of roots. Roots are refined to a bracket of a few ulps, by Newton's method inside
/// the bracket where rates are known (TOMS 748 otherwise and for the rate's roots); the
/// reported time is the bracket end past the crossing. A guard shifts by 16
/// ulps of its `scale` toward the side it fires from (hybrid_system.hpp's touching rule).
#pragma once
#include <functional>
#include <vector>

#include "hybrid/backend.hpp"

namespace vibrocoat::hybrid {

/// State of the mode at time t (empty for zero-dimensional modes), valid on the watched interval.
using StateOfTime = std::function<void(double t, Vec& x)>;

struct GuardHit {
  int guard = -1;  // -1: no guard fired on the interval
  double t = 0.0;  // local time just past the crossing
};

/// Watches the guards of one segment, interval by interval. A backend keeps one and restarts it
/// at every segment (its buffers are reused: no allocation per segment once sized).
class GuardWatch {
 public:
  /// Starts a segment at (t0, x0) and arms its guards: a guard non-zero there is armed; one
  /// that starts at zero is armed on the side its rate leaves to (its first bracket starts at
  /// its extremum), or, without rates, once it has left zero. sys, p and stats must outlive
  /// the segment.
  void begin(const HybridSystem& sys, int mode, const Vec& p, double t0, const Vec& x0,
             BackendStats& stats);

  /// The first guard firing on (a, b], a the previous call's b (or t0), with the state on
  /// [a, b] given by `state_at`; the earliest root wins, roots within a few ulps of each other go
  /// to the guard listed first.
  GuardHit watch(double b, const StateOfTime& state_at);

 private:
  // Values (shifted) and rates at t; spans and monotone stretches too where the system has
  // them, which the return value says.
  bool evaluate(double t, const StateOfTime& state_at, double* g, double* r, double* span,
                double* monotone);
  GuardHit piece(double b, const StateOfTime& state_at);
  /// Guard i's earliest crossing on [a_, root], root a crossing refined on a bracket that starts
  /// at a_: where spans exist, a march from a_ by them (each a proven stretch of one sign) until
  /// a point whose monotone stretch reaches root (or root itself), so a dip to the other side
  /// and back before root (two extrema within one sample, e.g. a landing that touches,
  /// separates and lands again) is found instead of stepped over.
  template <class GuardAndRate>
  double earliest_crossing(int i, double root, const GuardAndRate& guard_and_rate_at,
                           const StateOfTime& state_at);
  /// The next sample after a_, at most b: the sample step, or longer where every guard's span
  /// covers it, or shorter where a guard's linear extrapolation crosses zero sooner (just past
  /// it) and b is more than a sample step away.
  double next_sample(double b) const;

  const HybridSystem* sys_ = nullptr;
  int mode_ = 0;
  const Vec* p_ = nullptr;
  const std::vector<GuardSpec>* specs_ = nullptr;
  BackendStats* stats_ = nullptr;
  int n_ = 0;
  bool rates_ = false;
  double h_ = 0;  // sample spacing
  double a_ = 0;  // end of the interval watched so far
  // Per guard: shift, values, rates, sign-keeping spans and monotone stretches at a and b,
  // scratch values, rates, spans and monotone stretches (13 n doubles).
  std::vector<double> buf_;
  double *shift_ = nullptr, *ga_ = nullptr, *gb_ = nullptr, *ra_ = nullptr, *rb_ = nullptr,
         *sa_ = nullptr, *sb_ = nullptr, *ma_ = nullptr, *mb_ = nullptr, *gtmp_ = nullptr,
         *rtmp_ = nullptr, *stmp_ = nullptr, *mtmp_ = nullptr;
  bool spans_a_ = false, spans_b_ = false;  // whether sa_ / sb_ hold spans
  std::vector<char> armed_, from_zero_;
  // The state at the probed time, one buffer per dimension (segments alternate between modes,
  // e.g. rest and flight, without reallocating); x_ points at the segment's.
  std::vector<Vec> states_;
  Vec* x_ = nullptr;
};

/// A whole segment of a mode whose state is a known function of time (a zero-dimensional mode,
/// or a closed-form flow): up to t_stop or the first firing guard, with the grid's samples.
SegmentResult locate_first_guard(GuardWatch& watch, const HybridSystem& sys, int mode,
                                 const Vec& p, double t0, double t_stop,
                                 const StateOfTime& state_at, const SampleGrid& grid,
                                 const SampleSink& sink, BackendStats& stats);

}  // namespace vibrocoat::hybrid
