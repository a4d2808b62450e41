// The continuation's corrector next to a grazing, where the map's derivative in the parameter
// is singular on a scale far below the difference step while DP stays the model's own.
#include <doctest/doctest.h>

#include <cmath>

#include "bifurcation/continuation.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/shooting.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::bifurcation;
using vibrocoat::hybrid::models::DrumTabletParams;

namespace {

/// x' = A + B sqrt(sigma), sigma = lc - lambda - k x >= 0 (signature G: an impact whose speed
/// goes as sqrt(sigma)); x' = A + 1 where sigma < 0 (M: it is missed, the image jumps). DP is
/// analytic, -B k / (2 sqrt(sigma)); dP/dlambda, -B / (2 sqrt(sigma)), is left to the caller's
/// difference. With s = sqrt(sigma) the fixed point solves s^2 + k B s + k A + lambda - lc = 0:
/// x* = A + B s, multiplier -k B / (2 s), on a branch of finite slope dx*/dlambda =
/// -B / (2 s + k B) that ends at s = 0, lambda = lc - k A, with the multiplier -> -inf (the drum's
/// tangent impacts: multiplier x speed constant). With A = 0.5, B = k = 1, lc = 1.5 it ends at
/// lambda = 1 and doubles its period at s = 1/2, lambda = 1/4.
class GrazingMap final : public PoincareMap {
 public:
  static constexpr double kA = 0.5, kB = 1.0, kK = 1.0, kLc = 1.5;
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "lambda"; }
  std::string description() const override { return "grazing map"; }
  MapStep step(const Vec& x, double lambda, const MapRequest& q) const override {
    const double sigma = kLc - lambda - kK * x[0];
    MapStep s;
    const bool hit = sigma >= 0;
    s.x = Vec::Constant(1, hit ? kA + kB * std::sqrt(sigma) : kA + 1);
    s.signature.push_back(hit ? 'G' : 'M');
    if (q.jacobian) {
      if (sigma == 0) throw MapError("grazing map: tangent, no derivative");
      s.jacobian = Mat::Constant(1, 1, hit ? -kB * kK / (2 * std::sqrt(sigma)) : 0.0);
    }
    return s;
  }
  static double root(double lambda) {
    const double kb = kK * kB;
    return 0.5 * (-kb + std::sqrt(kb * kb + 4 * (kLc - lambda - kK * kA)));
  }
  static double fixed_point(double lambda) { return kA + kB * root(lambda); }
  static double multiplier(double lambda) { return -kK * kB / (2 * root(lambda)); }
};

}  // namespace

TEST_SUITE("bifurcation") {

// Proves: dP/dlambda next to a grazing is the closed form -1 / (2 sqrt(sigma)) to 1e-4 at
// sigma = 1e-7 (a tenth of the first difference step, where a fixed step 1e-6 is one-sided and
// 54 % off) by the shrinking step, and is flagged unresolved at sigma = 1e-13, closer than the
// smallest step.
TEST_CASE("grazing map: dP/dlambda resolves a square-root singularity below the difference "
          "step and flags one closer than its smallest step") {
  const GrazingMap map;
  const double lambda = 0.5;
  for (double sigma : {1e-5, 1e-7}) {
    CAPTURE(sigma);
    const Vec x = Vec::Constant(1, GrazingMap::kLc - lambda - sigma);
    const Iterate it = iterate_map(map, x, lambda, 1, true);
    CHECK(it.dparam_resolved);
    // The step stops shrinking where the one-sided differences agree to kParamCurvature (1 %):
    // the central difference's error h^2 P''' / 6 = (h / sigma)^2 / 16 times P is then below
    // 1e-4 of it (the rounding error 1e-16 / h, h >= 1e-10, is far smaller).
    CHECK_NEAR(it.dparam[0], -1 / (2 * std::sqrt(sigma)), 1e-4, 0.0);
  }
  const Vec x = Vec::Constant(1, GrazingMap::kLc - lambda - 1e-13);
  CHECK_FALSE(iterate_map(map, x, lambda, 1, true).dparam_resolved);
}

// Proves: the branch runs on the closed form x*(lambda) through its period doubling at 1/4 to
// within 1e-5 of its end at lambda = 1, where the multiplier passes -1e4 (a fixed difference
// step 1e-6 in lambda made the pseudo-arclength corrector linear from a distance ~1e-3 on and
// stopped the branch there with type none); every point's state and multiplier agree with the
// closed form.
TEST_CASE("grazing map: continuation follows the branch to its grazing end on the closed form "
          "while dP/dlambda becomes singular") {
  const GrazingMap map;
  const PeriodicOrbit start =
      find_periodic_orbit(map, Vec::Constant(1, GrazingMap::fixed_point(0.0) + 0.01), 0.0, 1);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = -0.5;
  o.lambda_max = 2;
  const Branch br = continue_branch(map, start, o);
  CAPTURE(br.end_reason);
  REQUIRE(br.points.size() > 10);
  const BranchPoint& last = br.points.back();
  CHECK(last.lambda > 1 - 1e-5);
  CHECK(std::abs(last.multipliers.front()) > 1e4);
  for (const BranchPoint& p : br.points) {
    CAPTURE(p.lambda);
    // The corrector solves |P(x) - x| to newton_tol 1e-11, so x is within 1e-11 / |1 - m| of
    // x*(lambda) (m < 0). m = -k B / (2 sqrt(sigma)) errs relatively by half of sigma's error:
    // k times x's, plus the rounding of sigma = lc - lambda - k x, a difference of O(1) terms
    // (a few 1e-16; m reaches -2.6e6 at sigma = 4e-14, where that alone is 0.3 %).
    const double m = GrazingMap::multiplier(p.lambda);
    const double sigma = std::pow(GrazingMap::root(p.lambda), 2);
    CHECK_NEAR(p.x[0], GrazingMap::fixed_point(p.lambda), 0.0, 1e-11);
    CHECK_NEAR(p.multipliers.front().real(), m,
               1e-12 + (1e-15 + 1e-11 / std::abs(1 - m)) / (2 * sigma), 0.0);
  }
  // The period doubling where the multiplier is -1: s = 1/2, lambda = 1.5 - 0.5 - 0.75.
  int doublings = 0;
  for (const SpecialPoint& sp : br.special) {
    if (sp.type != PointType::PeriodDoubling) continue;
    ++doublings;
    CHECK(sp.converged);
    CHECK_NEAR(sp.lambda, 0.25, 0.0, 1e-9);  // located to locate_tol 1e-10
  }
  CHECK(doublings == 1);
}

// Proves: at mu 0.4 (a/R 0.03) the period-2 orbit continued from Fr 4.74974 passes last round's
// `none` stop at 4.7497448053 and runs on by > 1e-3 in Fr toward the tangency of its `IR`
// return's impact (the impact's rate falls by > 30 along the way); the points there are the
// orbits that Newton shooting at fixed Fr finds on its own from a perturbed guess (a second
// solver, no parameter derivative).
TEST_CASE("drum frozen map, mu 0.4: the period-2 branch passes the former corrector stop at Fr "
          "4.7497448 toward the tangency of its impact") {
  DrumTabletParams p;
  p.mu = 0.4;
  p.impact_friction = vibrocoat::hybrid::models::ImpactFriction::Kept;  // the branch was measured with the article's rule
  const DrumFrozenMap map(p, DrumParameter::Fr);
  ShootingOptions so;
  so.noise_tol = ContinuationOptions{}.noise_tol;
  const PeriodicOrbit start =
      find_periodic_orbit(map, (Vec(2) << 2.8619, 5.3412).finished(), 4.74974, 2, so);
  REQUIRE(start.converged);
  REQUIRE(start.signature == "IVL|IR");
  ContinuationOptions o;
  o.ds = 1e-5;
  o.lambda_min = 4.7;
  o.lambda_max = 4.76;
  const Branch br = continue_branch(map, start, o);
  CAPTURE(br.end_reason);
  REQUIRE(br.points.size() > 10);
  const BranchPoint& last = br.points.back();
  CHECK(last.lambda > 4.7497448053 + 1e-3);
  auto impact_rate = [&](const BranchPoint& q) {
    const Iterate it = iterate_map(map, q.x, q.lambda, 2, false, true);
    double r = INFINITY;  // the squared rate of the nearest tangent event, scaled
    for (const BoundaryQuantity& b : it.boundaries)
      if (b.kind == PointType::Grazing && std::isfinite(b.value)) r = std::min(r, b.value);
    return std::sqrt(r);
  };
  CHECK(impact_rate(last) < impact_rate(br.points.front()) / 30);
  for (std::size_t i = br.points.size() / 4; i < br.points.size(); i += br.points.size() / 4) {
    const BranchPoint& q = br.points[i];
    CAPTURE(q.lambda);
    Vec guess = q.x;
    guess[0] += 1e-6 / (1 + max_abs(q.multipliers));  // its image residual about 1e-6
    const PeriodicOrbit o1 = find_periodic_orbit(map, guess, q.lambda, 2, so);
    CAPTURE(o1.residual);
    CAPTURE(o1.iterations);
    CAPTURE(max_abs(q.multipliers));
    REQUIRE(o1.converged);
    // Both stop at the noise floor noise_tol (1 + |m|) of the residual, so each lies within
    // about noise_tol = 1e-8 of the exact orbit (the residual over |1 - m|).
    CHECK_NEAR(wrap_pi(o1.x[0] - q.x[0]), 0.0, 0.0, 3e-8);
    CHECK_NEAR(o1.x[1], q.x[1], 0.0, 3e-8 * (1 + std::abs(q.x[1])));
  }
}

}  // TEST_SUITE
