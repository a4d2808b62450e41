/// The period-doubling boundary in a plane of two parameters (a/R, Fr): for each value of the
/// second parameter, the primary period-1 branch is continued in lambda (Fr) from its stable
/// start until its first period doubling, which is located to locate_tol (natural-parameter
/// continuation of the bifurcation point in the second parameter, each value independent, so the
/// values are shared among OpenMP threads).
///
/// continue_period_doubling follows one period doubling in both parameters instead: the
/// augmented system {P^k(x; lambda, mu) - x = 0, det(DP^k + I) = 0} in (x, lambda) is written as
/// the fixed points of the map Q(x, lambda; mu) = (x, lambda) + residual and continued in mu by
/// the same pseudo-arclength code (so the curve may turn back). The Jacobian of the residual is
/// a central difference of the analytic DP^k (second derivatives; the first stay analytic).
///
/// Counted as the boundary: the first smooth period doubling (a multiplier through -1), or a
/// border collision at which a multiplier jumps across -1 (a non-smooth period doubling), which
/// is flagged in `type`.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bifurcation/continuation.hpp"

namespace vibrocoat::bifurcation {

struct BoundaryPoint {
  double second = 0;   // e.g. a/R
  bool found = false;
  double lambda = 0;   // e.g. Fr at the period doubling
  double lambda_lo = 0, lambda_hi = 0;
  bool converged = false;
  PointType type = PointType::None;  // PeriodDoubling or BorderCollision; None: not found
  double multiplier = 0;
  std::string note;    // why none was found
};

/// `family(second)` makes the map at one value of the second parameter (varying lambda).
using MapFamily = std::function<std::unique_ptr<PoincareMap>(double second)>;

/// `x0` and `transient` find the start orbit at lambda_start (iterate, then Newton).
std::vector<BoundaryPoint> period_doubling_boundary(const MapFamily& family,
                                                    const std::vector<double>& second_values,
                                                    const Vec& x0, double lambda_start,
                                                    int transient,
                                                    const ContinuationOptions& options,
                                                    int threads = 0);

struct PeriodDoublingCurve {
  std::vector<BoundaryPoint> curve;  // the continuation's points, ordered by mu
  std::vector<BoundaryPoint> at;     // the curve solved exactly at the requested mu values
};

/// Two-parameter continuation of the period doubling `pd` (located at second = mu0) over
/// [mu_min, mu_max] (converged: the corrector met newton_tol; multiplier: the base orbit's
/// multiplier nearest -1 there). Each value of `at` is then solved on the curve by Newton at
/// fixed mu from the nearest curve point.
PeriodDoublingCurve continue_period_doubling(const MapFamily& family, const SpecialPoint& pd,
                                             double mu0, double mu_min, double mu_max,
                                             ContinuationOptions options,
                                             const std::vector<double>& at = {});

/// The stable period-1 orbit at lambda reached from x0 after `transient` returns (converged =
/// false if the iterates do not settle on a period-1 orbit).
PeriodicOrbit settle_on_orbit(const PoincareMap& map, const Vec& x0, double lambda,
                              int transient, int period = 1);

}  // namespace vibrocoat::bifurcation
