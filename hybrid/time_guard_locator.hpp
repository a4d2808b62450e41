/// Locates the first firing guard of a mode whose state is a known function of time (a
/// zero-dimensional mode, or a mode with a closed-form flow): scalar root finding, no ODE.
///
/// Guards are sampled every `h` (the mode's sample_step); between two samples a root is bracketed
/// either by a sign change or, when a guard dips to the other side and back (a grazing lift-off),
/// by the extremum found as a root of the guard's rate. Roots are then refined with TOMS 748 to
/// a bracket of a few ulps; the returned time is the bracket end past the crossing.
#pragma once
#include <functional>

#include "hybrid/backend.hpp"

namespace vibrocoat::hybrid {

/// State of the mode at time t (empty for zero-dimensional modes).
using StateOfTime = std::function<void(double t, Vec& x)>;

SegmentResult locate_first_guard(const HybridSystem& sys, int mode, const Vec& p, double t0,
                                 double t_stop, const StateOfTime& state_at,
                                 const SampleGrid& grid, const SampleSink& sink,
                                 BackendStats& stats);

}  // namespace vibrocoat::hybrid
