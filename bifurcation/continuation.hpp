/// Pseudo-arclength continuation of periodic orbits of a Poincare map in one parameter, with
/// step-size control, test functions, location of special points and branch switching.
///
/// Unknowns u = (x, lambda / param_scale). Predictor: the tangent, the null vector of
/// [DP^k - I, dP^k/dlambda]. Corrector: Newton on {P^k(x) - x = 0, t.(u - u_pred) = 0} to
/// newton_tol, or to the map's noise floor below noise_tol. Where dP^k/dlambda, a difference
/// (shooting.hpp), is not resolved (a grazing closer than its smallest step: the image goes as
/// the square root of the distance, and a wrong column makes Newton linear) the corrector holds
/// lambda at the prediction's instead, on the branch's graph over lambda (|t_lambda| >= 1e-3;
/// the arclength where that fails), and the chord from the last point replaces the tangent.
/// Step control: the step grows by 1.5 after a corrector that converged in <= 3 iterations,
/// halves on failure (no convergence, a corrected point farther than 2 ds from the last one, or
/// a tangent turning by more than acos(min_chord_cos)). Before the step falls below ds_min a
/// kink just ahead (a signature change with a continuous image, where dP/dlambda, one-sided
/// next to it, turns the tangent sharply) is crossed by a natural-parameter step: the orbit at
/// lambda + d (d = 1e-7 to 1e-4 max(1, |lambda|)) by Newton at fixed lambda from the last
/// point's state, with no tangent through the kink, accepted near the prediction; the kink is
/// then bisected in lambda the same way. Otherwise the branch ends below ds_min, and so does one
/// that crawls (100 accepted steps in a row below 1e3 ds_min: a corrector that converges only
/// at the noise floor, too slowly to grow the step).
///
/// Along the branch (BifurcationKit / COCO practice, STYLE.md):
///  - det(DP^k + I) changes sign: period doubling (a multiplier through -1);
///  - det(DP^k - I) changes sign: fold if lambda turns back there, else a branch point;
///  - the signature changes: a non-smooth bifurcation (border collision or grazing, named by the
///    map). Test functions are compared only between points of equal signature: across a
///    signature change the multipliers jump, which is noted on the non-smooth point;
///  - a decision quantity of the map (MapStep::decisions) changes sign while the signature stays:
///    a continuous border collision (the map is continuous there, its Jacobian jumps), located by
///    bisection on that quantity's sign along the chord (projected on the branch as below) and
///    recorded as a border_collision that the branch goes on through; the test functions are
///    not compared across it (the multipliers jump, noted as above). A kink the corrector cannot
///    step over is crossed at fixed lambda as below, accepted where the signature changes or a
///    decision quantity changes sign.
/// Special points are located on the branch: a point between two bracketing branch points is
/// parametrised by its position theta in [0, 1] along their chord and projected onto the branch
/// orthogonally to the chord (Newton); the test function of theta is solved by TOMS 748 (smooth
/// points), the signature change by bisection (non-smooth points), until the bracket in lambda
/// is below locate_tol.
/// A branch that ends (no orbit beyond: the map jumps) is located as a tangency: of the map's
/// boundary quantities (poincare_map.hpp) the one nearest 0 at the last point is driven to 0
/// along the branch, each trial parameter's orbit solved by Newton shooting predicted from the
/// nearest orbit found along the chord of the last two (the branch's tangent at first), by a
/// secant safeguarded by the bracket [last orbit found, first parameter without the branch's
/// orbit] (that side tried again from the orbit next to it where the quantity's zero lies
/// beyond it), until the bracket is below locate_tol; converged if the quantity's zero (to
/// first order) lies inside it. Where no quantity vanishes there the end stays a bracketed
/// jump (converged = false, and the note says so), or, where one return just beyond still maps
/// the predicted orbit point within 1e-6 (1 + largest |multiplier|) of itself with the same
/// signature, a stop of type None (the corrector failed on a continuous map: not a bifurcation). A signature change located by bisection is
/// named the same way: by the quantity on the first side that has shrunk most (by at least 1e3)
/// from the last branch point to the located point.
/// An end where an event becomes tangent (a Tangency::EventTangent quantity, the squared rate of
/// an impact, falls to 0: the map is singular there, multiplier ~ 1 / rate, and Newton cannot
/// reach the tangency) is located from the other side of the grazing, where the map is smooth:
/// the zero of the event's rate is extrapolated linearly from the last two branch points; the
/// near-miss orbit is the impacting one with that event's section crossing dropped (period k - 1,
/// seeded by each orbit point after the crossing, or period k if the event crossed no section),
/// solved by Newton at fixed lambda just beyond that zero (or, if it is not real there, just
/// before it: both orbits on one side annihilate at the grazing, a non-smooth fold), accepted
/// where its least Tangency::ExtremumTouch quantity (the near miss's gap minimum) is positive and
/// below 1e-3; that quantity is then driven to 0 along the near-miss branch by the end locator
/// above. The branch goes on as the near-miss orbit (SpecialPoint::continues).
#pragma once
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bifurcation/shooting.hpp"

namespace vibrocoat::bifurcation {

/// A computation stopped because its stop_requested() said so (e.g. Ctrl-C in the app).
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ContinuationOptions {
  double ds = 0.01;        // first step (scaled arclength)
  double ds_min = 1e-7;
  double ds_max = 0.05;
  int max_points = 2000;
  double lambda_min = -1e300, lambda_max = 1e300;  // the branch ends where it leaves this range
  double param_scale = 1.0;  // lambda enters the arclength as lambda / param_scale
  int direction = +1;        // initial sign of d lambda
  double newton_tol = 1e-11;
  // A corrector whose residual stalls (a Newton step that does not lower it) below this times
  // (1 + the largest |multiplier|) is accepted: the map's own noise floor, the integration's
  // error amplified by the orbit's multipliers and by nearly tangent events (e.g. |P^k(x) - x|
  // at fixed Fr scatters over 5e-11 to 1e-8 with multiplier -60 at mu 0.4, Fr 4.7497, and over
  // 1e-8 to 2e-7 with -9.5e3 at 4.75099), which would otherwise end the branch where nothing
  // happens; the orbit point is then within about noise_tol of the exact one.
  double noise_tol = 1e-8;
  int newton_max_iterations = 12;
  double locate_tol = 1e-10;  // bracket width in lambda of located special points
  double min_chord_cos = 0.5; // a step whose tangent turns more than this is retried smaller
  bool detect_smooth = true;  // locate period doublings / folds (off for augmented systems)
  /// Polled before each continuation step: returning true ends continue_branch (and
  /// period_doubling_boundary, continue_period_doubling) with Cancelled. Empty: never. May be
  /// called from several threads at once (period_doubling_boundary).
  std::function<bool()> stop_requested;
};

struct BranchPoint {
  Vec x;
  double lambda = 0;
  Multipliers multipliers;
  double test_pd = 0, test_fold = 0;
  std::string signature;
  double drift = 0, cycles = 0;
  bool stable = false;
  std::vector<BoundaryQuantity> decisions;  // Iterate::decisions of the point's k returns
};

/// How the multipliers pass the unit circle at a non-smooth point (a jump, not a smooth passage).
enum class MultiplierJump { None, AcrossMinusOne, AcrossPlusOne };

struct SpecialPoint {
  PointType type = PointType::None;
  int branch = 0;
  int period = 1;
  double lambda = 0;
  double lambda_lo = 0, lambda_hi = 0;  // bracketing interval
  bool converged = false;
  Vec x;
  std::complex<double> multiplier;  // nearest -1 (PD), +1 (fold), largest modulus otherwise
  Mat monodromy;
  std::string signature_before, signature_after;
  MultiplierJump jump = MultiplierJump::None;  // what `note` says in words, for decisions
  bool ends_branch = false;  // no orbit continues the branch beyond this point
  int beyond = 0;            // at a branch end: the sign of d lambda past it (+-1; 0 elsewhere)
  std::string note;
  // Non-smooth points located as tangencies (converged: the boundary quantity vanishes inside
  // the bracket): the event that appears or disappears and the residuals at the bracket's end
  // on the branch's side.
  std::string event;
  double orbit_residual = std::numeric_limits<double>::quiet_NaN();     // |P^k(x) - x|_inf
  double boundary_residual = std::numeric_limits<double>::quiet_NaN();  // the quantity there
  // A grazing located from the near-miss side (period_after > 0): the near-miss orbit's period
  // on the section, and that orbit a little beyond the grazing, where the branch goes on
  // (`continues`, converged; analyse continues it) unless it is real on the impacting side
  // too (a non-smooth fold: ends_branch).
  int period_after = 0;
  PeriodicOrbit continues;
};

struct Branch {
  int id = 0;
  int period = 1;
  std::vector<BranchPoint> points;
  std::vector<SpecialPoint> special;
  std::string end_reason;
  int corrector_failures = 0;
};

/// Continues the converged orbit `start` until the branch leaves [lambda_min, lambda_max], or
/// the step falls below ds_min, or max_points is reached.
Branch continue_branch(const PoincareMap& map, const PeriodicOrbit& start,
                       const ContinuationOptions& options, int branch_id = 0);

/// Branch switching at a period doubling of a period-k orbit: seeds the period-2k orbit from the
/// eigenvector of the multiplier -1, on either side of the bifurcation, and returns the first
/// genuine period-2k orbit found (converged = false if none). `offset` is the parameter offset
/// of the seed from the bifurcation.
PeriodicOrbit switch_at_period_doubling(const PoincareMap& map, const SpecialPoint& pd,
                                        double offset, const ShootingOptions& shooting = {});

}  // namespace vibrocoat::bifurcation
