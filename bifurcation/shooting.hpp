/// Periodic orbits of a Poincare map by Newton shooting on G(x) = P^k(x) - x = 0 (angle components
/// modulo 2 pi) with the dense Jacobian DP^k - I; DP^k is the chain product of the one-return
/// Jacobians the map supplies (analytic or saltation-matrix derivatives, never differences here).
/// Floquet multipliers are the eigenvalues of DP^k (Eigen's EigenSolver). A Newton step whose
/// image residual grows tenfold is halved (backtracking): near a discontinuity of the map (a
/// grazing that adds an impact, a landing that turns a slide into a relaunch) a full step lands
/// on another piece, O(1) away, and plain Newton cycles there without progress.
#pragma once
#include <complex>
#include <string>
#include <vector>

#include "bifurcation/poincare_map.hpp"

namespace vibrocoat::bifurcation {

using Multipliers = std::vector<std::complex<double>>;

/// k returns of the map from x0, with the chained Jacobians when requested.
struct Iterate {
  Vec x;            // P^k(x0), angles reduced
  Mat monodromy;    // DP^k
  Vec dparam;       // dP^k / dlambda
  // false where a difference in lambda did not resolve the returns' curvature (a grazing
  // closer than the smallest step, kParamStepShrinks): dparam may then be off by O(1)
  bool dparam_resolved = true;
  std::string signature;  // the k one-return signatures joined by '|'
  double drift = 0, cycles = 0;
  std::vector<Vec> orbit;  // x0, P(x0), ..., P^(k-1)(x0)
  std::vector<BoundaryQuantity> boundaries;  // of the k returns, in order
  std::vector<BoundaryQuantity> decisions;   // MapStep::decisions of the k returns, in order
};

/// Relative step of the difference in lambda used when a map gives no dP/dlambda (central, or
/// within the step of a signature change or a jump of the image one-sided on the side that keeps
/// the return's piece, with Richardson's correction). It shrinks by 10, up to kParamStepShrinks
/// times, where the return is curved on its scale: where the two one-sided differences differ by
/// more than kParamCurvature of their size (the central difference's error is then about
/// kParamCurvature^2 of it), or where both sides leave the piece.
inline constexpr double kParamDifferenceStep = 1e-6;
inline constexpr int kParamStepShrinks = 4;
inline constexpr double kParamCurvature = 1e-2;

Iterate iterate_map(const PoincareMap& map, const Vec& x0, double lambda, int k, bool jacobian,
                    bool boundaries = false);

/// Eigenvalues of DP^k, sorted by decreasing modulus.
Multipliers floquet_multipliers(const Mat& monodromy);
double max_abs(const Multipliers& m);
/// The multiplier nearest `target` (-1 for period doubling, +1 for a fold).
std::complex<double> nearest_multiplier(const Multipliers& m, double target);
/// det(DP^k + I) (period doubling) and det(DP^k - I) (fold) test functions.
double test_period_doubling(const Mat& monodromy);
double test_fold(const Mat& monodromy);

struct ShootingOptions {
  double tol = 1e-12;     // on |G|_inf (rad for phases)
  // A residual that a Newton step does not lower is accepted below this times (1 + the largest
  // |multiplier|): the map's noise floor (ContinuationOptions::noise_tol); 0: never.
  double noise_tol = 0;
  int max_iterations = 40;
  double max_step = 0.5;  // Newton step clipped to this infinity norm
  // Halvings of a Newton step whose image residual grows by more than kBacktrackGrowth (the
  // step crossed a discontinuity of the map, or left the Jacobian's range of validity).
  int max_backtracks = 30;
};

/// Growth of the residual over one Newton step above which the step is halved.
inline constexpr double kBacktrackGrowth = 10;

struct PeriodicOrbit {
  Vec x;
  double lambda = 0;
  int period = 1;  // map returns per orbit
  bool converged = false;
  int iterations = 0;
  double residual = 0;
  Mat monodromy;
  Multipliers multipliers;
  std::string signature;
  double drift = 0;   // Delta psi per orbit
  double cycles = 0;  // forcing periods per orbit
  bool stable() const { return max_abs(multipliers) < 1.0; }
};

/// Newton shooting at fixed lambda. Never throws on non-convergence (converged = false);
/// MapError from the map is caught the same way.
PeriodicOrbit find_periodic_orbit(const PoincareMap& map, const Vec& x0, double lambda,
                                  int period, const ShootingOptions& options = {});

/// Fills monodromy, multipliers, signature, drift and cycles of an orbit at (x, lambda).
void evaluate_orbit(const PoincareMap& map, PeriodicOrbit& orbit);

}  // namespace vibrocoat::bifurcation
