// The generic machinery on maps with known bifurcations (no ODE).
#include <doctest/doctest.h>

#include <cmath>

#include "tests/support/near.hpp"
#include "bifurcation/continuation.hpp"
#include "bifurcation/orbit_diagram.hpp"
#include "bifurcation/shooting.hpp"
#include "tests/bifurcation/test_maps.hpp"

using namespace vibrocoat::bifurcation;
using testing::FoldMap;
using testing::HenonMap;
using testing::LogisticMap;
using testing::first_of;

TEST_SUITE("bifurcation") {

TEST_CASE("Newton shooting finds the logistic fixed point 1 - 1/r with multiplier 2 - r") {
  LogisticMap map;
  const PeriodicOrbit o = find_periodic_orbit(map, Vec::Constant(1, 0.5), 2.7, 1);
  REQUIRE(o.converged);
  // Newton converges quadratically to round-off.
  CHECK_NEAR(o.x[0], 1 - 1 / 2.7, 0.0, 1e-13);
  CHECK_NEAR(o.multipliers.front().real(), 2 - 2.7, 0.0, 1e-12);
  CHECK(o.iterations <= 8);
}

TEST_CASE("logistic map: continuation locates the period doubling at r = 3 to 1e-8") {
  LogisticMap map;
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, 0.5), 2.5, 1);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = 2.0;
  o.lambda_max = 3.4;
  const Branch br = continue_branch(map, start, o);
  CHECK(br.end_reason == "left the parameter range");
  const SpecialPoint* pd = first_of(br, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  CHECK(pd->converged);
  CHECK(std::abs(pd->lambda - 3.0) < 1e-8);
  CHECK(pd->lambda_lo <= pd->lambda_hi);
  CHECK_NEAR(pd->multiplier.real(), -1.0, 0.0, 1e-7);  // 2 - lambda with lambda to 1e-8
  CHECK(br.special.size() == 1);  // nothing else on this branch
}

TEST_CASE("logistic map: branch switching at r = 3 follows period 2 to its doubling at "
          "r = 1 + sqrt(6) to 1e-8") {
  LogisticMap map;
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, 0.5), 2.5, 1);
  ContinuationOptions o;
  o.lambda_min = 2.0;
  o.lambda_max = 3.5;
  const Branch br = continue_branch(map, start, o);
  const SpecialPoint* pd = first_of(br, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  const PeriodicOrbit two = switch_at_period_doubling(map, *pd, 1e-3);
  REQUIRE(two.converged);
  CHECK(two.period == 2);
  CHECK(two.lambda > 3.0);  // supercritical: period 2 exists beyond r = 3
  o.direction = two.lambda > pd->lambda ? +1 : -1;
  const Branch br2 = continue_branch(map, two, o, 1);
  const SpecialPoint* pd2 = first_of(br2, PointType::PeriodDoubling);
  REQUIRE(pd2 != nullptr);
  CHECK(pd2->converged);
  CHECK(std::abs(pd2->lambda - (1 + std::sqrt(6.0))) < 1e-8);
  CHECK(pd2->period == 2);
}

TEST_CASE("Henon map: the 2-D Jacobian chain and EigenSolver give the period doubling at "
          "a = 3 (1 - b)^2 / 4") {
  const double b = 0.3;
  HenonMap map(b);
  // Fixed point at a = 0.1: x = (-(1 - b) + sqrt((1 - b)^2 + 4a)) / (2a).
  const double a0 = 0.1;
  const double x = (-(1 - b) + std::sqrt((1 - b) * (1 - b) + 4 * a0)) / (2 * a0);
  Vec x0(2);
  x0 << x, b * x;
  const PeriodicOrbit start = find_periodic_orbit(map, x0, a0, 1);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = 0.0;
  o.lambda_max = 0.5;
  const Branch br = continue_branch(map, start, o);
  const SpecialPoint* pd = first_of(br, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  CHECK(std::abs(pd->lambda - 3 * (1 - b) * (1 - b) / 4) < 1e-8);
}

TEST_CASE("fold map: continuation passes the fold at lambda = 0 and the period doubling at "
          "lambda = 1 without losing the branch") {
  FoldMap map;
  // Start on the lower branch x = -sqrt(0.5), heading to smaller lambda.
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, -0.7), 0.5, 1);
  REQUIRE(start.converged);
  CHECK_NEAR(start.x[0], -std::sqrt(0.5), 0.0, 1e-12);  // Newton to round-off
  ContinuationOptions o;
  o.direction = -1;
  o.lambda_min = -0.5;
  o.lambda_max = 1.5;
  const Branch br = continue_branch(map, start, o);
  CHECK(br.end_reason == "left the parameter range");
  const SpecialPoint* fold = first_of(br, PointType::Fold);
  REQUIRE(fold != nullptr);
  CHECK(fold->converged);
  CHECK(std::abs(fold->lambda) < 1e-8);
  CHECK(std::abs(fold->x[0]) < 1e-4);
  const SpecialPoint* pd = first_of(br, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  CHECK(std::abs(pd->lambda - 1.0) < 1e-8);
  // The branch came back on x = +sqrt(lambda) and went on past the period doubling.
  const BranchPoint& end = br.points.back();
  CHECK(end.lambda > 1.5);
  CHECK_NEAR(end.x[0], std::sqrt(end.lambda), 0.0, 1e-9);  // the corrector's tolerance
  CHECK_FALSE(end.stable);
}

TEST_CASE("logistic orbit diagram: period 1 below r = 3, 2 up to 1 + sqrt(6), 4 up to "
          "3.5440903, none at r = 3.9") {
  OrbitDiagramOptions o;
  o.grid = {2.8, 3.2, 3.5, 3.9};
  o.x0 = Vec::Constant(1, 0.3);
  o.transient = 2000;
  o.record = 200;
  o.period_tol = 1e-9;
  o.max_period = 64;
  const auto cols = orbit_diagram([] { return std::make_unique<LogisticMap>(); }, o);
  REQUIRE(cols.size() == 4);
  CHECK(cols[0].period == 1);
  CHECK(cols[1].period == 2);
  CHECK(cols[2].period == 4);
  CHECK(cols[3].period == 0);
  CHECK_NEAR(cols[1].cycles, 2.0, 0.0, 1e-12);  // two iterations of a map with period 1
}

}  // TEST_SUITE

TEST_SUITE("bifurcation") {

TEST_CASE("logistic map: repeated branch switching follows the cascade to r = 3.5440903596 "
          "(period 4) and 3.5644072661 (period 8), Feigenbaum ratio near 4.7") {
  LogisticMap map;
  ContinuationOptions o;
  o.lambda_min = 2.0;
  o.lambda_max = 3.57;
  PeriodicOrbit orbit = find_periodic_orbit(map, Vec::Constant(1, 0.5), 2.5, 1);
  std::vector<double> r;
  for (int level = 0; level < 4; ++level) {
    REQUIRE(orbit.converged);
    const Branch br = continue_branch(map, orbit, o, level);
    const SpecialPoint* pd = first_of(br, PointType::PeriodDoubling);
    REQUIRE(pd != nullptr);
    CHECK(pd->converged);
    r.push_back(pd->lambda);
    orbit = switch_at_period_doubling(map, *pd, 1e-5);
    o.direction = orbit.lambda > pd->lambda ? 1 : -1;
  }
  CHECK(std::abs(r[0] - 3.0) < 1e-8);
  CHECK(std::abs(r[1] - (1 + std::sqrt(6.0))) < 1e-8);
  CHECK(std::abs(r[2] - 3.5440903596) < 1e-8);
  CHECK(std::abs(r[3] - 3.5644072661) < 1e-8);
  const double delta = (r[2] - r[1]) / (r[3] - r[2]);
  // From the 2nd and 3rd doubling intervals the ratio is 4.6563 (published r_n), 0.013 short of
  // Feigenbaum's limit: abs 0.02.
  CHECK_NEAR(delta, 4.6692, 0.0, 0.02);
}

/// x' = x / 2 + lambda while x + lambda < 3 (signature A, boundary quantity 3 - x - lambda),
/// else x' = x / 2 + lambda + 1 (B, or A again if the jump is `unmarked`: a grazing of an impact
/// section that adds an impact keeps the event letters): the A orbit x* = 2 lambda ends at
/// lambda = 1, where the map jumps by 1 and its quantity 3 - 3 lambda vanishes. dP/dlambda = 1
/// is left to the caller.
class JumpMap final : public PoincareMap {
 public:
  explicit JumpMap(bool unmarked = false) : unmarked_(unmarked) {}
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "lambda"; }
  std::string description() const override { return "jump map"; }
  MapStep step(const Vec& x, double lambda, const MapRequest& q) const override {
    MapStep s;
    const bool a = x[0] + lambda < 3;
    s.x = Vec::Constant(1, x[0] / 2 + lambda + (a ? 0.0 : 1.0));
    s.signature.push_back(a || unmarked_ ? 'A' : 'B');
    if (q.jacobian) s.jacobian = Mat::Constant(1, 1, 0.5);
    s.boundaries.push_back({PointType::BorderCollision, "x + lambda reaches 3",
                            a ? 3 - x[0] - lambda : -1.0});
    return s;
  }

 private:
  bool unmarked_;
};

// Proves: next to a jump of the map (within the difference step 1e-6 of lambda) dP/dlambda is
// the one-sided difference of the side that keeps the signature and does not jump (the closed
// form 1, not the jump / 2h = 5e5 of a central difference), also where the event letters do
// not change across the jump, so continuation runs up to the jump and the end is located where
// the boundary quantity vanishes: lambda = 1 exactly.
TEST_CASE("jump map: dP/dlambda stays one-sided next to a jump, marked by the signature or not, "
          "and the branch end is located at its vanishing boundary quantity, lambda = 1") {
  for (bool unmarked : {false, true}) {
    CAPTURE(unmarked);
    const JumpMap map(unmarked);
    for (double lambda : {1 - 3e-7, 1 - 1e-9}) {
      const Iterate it = iterate_map(map, Vec::Constant(1, 2 * lambda), lambda, 1, true);
      CAPTURE(lambda);
      REQUIRE(it.signature == "A");
      // A one-sided difference of a linear map: exact to round-off / h ~ 1e-10.
      CHECK_NEAR(it.dparam[0], 1.0, 0.0, 1e-8);
    }
    const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, 1.0), 0.5, 1);
    REQUIRE(start.converged);
    const SpecialPoint end = testing::solved_branch_end(
        map, start, 0, 2, +1, PointType::BorderCollision, "x + lambda reaches 3");
    // Located to locate_tol (1e-10) in lambda; the quantity is linear, so the secant is exact.
    CHECK_NEAR(end.lambda, 1.0, 0.0, 1e-9);
  }
}

/// x' = x / 2 + g(lambda) / 2 with g = 1 below lambda = 1 (signature A) and 1 + 10 (lambda - 1)
/// above (B): a continuous map whose fixed point x* = g(lambda) has a kink at lambda = 1, where
/// the branch turns from dx/dlambda = 0 to 10 (by 84 degrees). dP/dlambda is left to the caller.
class KinkMap final : public PoincareMap {
 public:
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "lambda"; }
  std::string description() const override { return "kink map"; }
  MapStep step(const Vec& x, double lambda, const MapRequest& q) const override {
    MapStep s;
    const bool a = lambda < 1;
    s.x = Vec::Constant(1, x[0] / 2 + 0.5 * (a ? 1.0 : 1 + 10 * (lambda - 1)));
    s.signature.push_back(a ? 'A' : 'B');
    if (q.jacobian) s.jacobian = Mat::Constant(1, 1, 0.5);
    return s;
  }
};

// Proves: next to a kink (a signature change with a continuous image) dP/dlambda is the
// one-sided difference of the return's own side (0, not the central mix 2.5), and the branch
// crosses the kink by a natural-parameter step (the pseudo-arclength step cannot: the tangent
// turns by 84 degrees and a corrected point lies sqrt(101) ds away), so it runs on to the
// range's end on the closed form x* = g(lambda), with the kink located at lambda = 1.
TEST_CASE("kink map: dP/dlambda one-sided next to a kink, and the branch crosses it by a "
          "natural-parameter step, the kink located at lambda = 1") {
  const KinkMap map;
  const Iterate left = iterate_map(map, Vec::Constant(1, 1.0), 1 - 1e-7, 1, true);
  // The left side is flat in lambda: a one-sided difference is exact to round-off / h.
  CHECK_NEAR(left.dparam[0], 0.0, 0.0, 1e-8);
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, 1.0), 0.5, 1);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = 0;
  o.lambda_max = 2;
  const Branch br = continue_branch(map, start, o);
  CHECK(br.end_reason == "left the parameter range");
  REQUIRE(br.special.size() == 1);
  const SpecialPoint& kink = br.special.front();
  CHECK(kink.type == PointType::BorderCollision);
  CHECK_FALSE(kink.ends_branch);
  CHECK(kink.signature_before == "A");
  CHECK(kink.signature_after == "B");
  // Bisected to locate_tol (1e-10) in lambda.
  CAPTURE(kink.lambda_lo);
  CAPTURE(kink.lambda_hi);
  CHECK(kink.converged);
  CHECK_NEAR(kink.lambda, 1.0, 0.0, 1e-9);
  // The fixed points of a linear map, solved to newton_tol (1e-11) with Jacobian 1/2.
  for (const auto& p : br.points)
    CHECK_NEAR(p.x[0], p.lambda < 1 ? 1.0 : 1 + 10 * (p.lambda - 1), 0.0, 1e-9);
}

/// x' = x / 2 + lambda + 2e-10 sin(1e12 x): the fixed point 2 lambda (to 4e-10) of a map
/// whose value carries a deterministic noise of 2e-10, above newton_tol (1e-11), as a map
/// near a nearly tangent event does.
/// With `gain` g: x' = 2 lambda + g (x - 2 lambda) + (1 - g) 4e-10 sin(1e12 x), an orbit of
/// multiplier g whose value carries noise 4e-10 |1 - g| (an unstable orbit amplifies it); the
/// default g = 1/2 is the map above.
class NoisyMap final : public PoincareMap {
 public:
  explicit NoisyMap(double gain = 0.5) : gain_(gain) {}
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "lambda"; }
  std::string description() const override { return "noisy map"; }
  MapStep step(const Vec& x, double lambda, const MapRequest& q) const override {
    MapStep s;
    s.x = Vec::Constant(1, 2 * lambda + gain_ * (x[0] - 2 * lambda) +
                               (1 - gain_) * 4e-10 * std::sin(1e12 * x[0]));
    s.signature.push_back('N');
    if (q.jacobian) {
      s.jacobian = Mat::Constant(1, 1, gain_);
      s.dparam = Vec::Constant(1, 2 * (1 - gain_));
    }
    return s;
  }

 private:
  double gain_;
};

/// The branch of a noisy map continued from x = 1 at lambda = 1/2 over [0, 1].
Branch noisy_branch(const NoisyMap& map, double noise_tol) {
  PeriodicOrbit start;
  start.x = Vec::Constant(1, 1.0);
  start.lambda = 0.5;
  start.converged = true;
  ContinuationOptions o;
  o.lambda_min = 0;
  o.lambda_max = 1;
  o.noise_tol = noise_tol;
  return continue_branch(map, start, o);
}

// Proves: a corrector whose residual stalls at the map's noise floor (2e-10, above
// newton_tol 1e-11, below noise_tol 1e-8) is accepted, so the branch runs over the whole range
// instead of ending where nothing happens, and its points are the fixed points 2 lambda.
TEST_CASE("noisy map: continuation accepts a residual stalled at the map's noise floor and "
          "follows x = 2 lambda over the whole range") {
  const NoisyMap map;
  const Branch br = noisy_branch(map, ContinuationOptions{}.noise_tol);
  CHECK(br.end_reason == "left the parameter range");
  CHECK(br.special.empty());
  REQUIRE(br.points.size() > 5);
  // The fixed point of the noisy map lies within 2 * 2e-10 of 2 lambda; the corrector stops
  // at the noise floor, a few noise amplitudes off.
  for (const auto& p : br.points) CHECK_NEAR(p.x[0], 2 * p.lambda, 0.0, 5e-9);
  // Without the floor the same branch ends at once (the control).
  CHECK(noisy_branch(map, 0).end_reason != "left the parameter range");
}

// Proves: the accepted noise floor grows with the orbit's multipliers: an orbit of multiplier
// -59 whose residual carries noise 2.4e-8 (above noise_tol 1e-8, below 60 noise_tol) is
// followed over the whole range, on x = 2 lambda to the noise the map leaves on x (4e-10).
TEST_CASE("noisy unstable map: the noise floor scales with 1 + |multiplier|, so an orbit of "
          "multiplier -59 is followed over the whole range") {
  const NoisyMap map(-59);
  const Branch br = noisy_branch(map, ContinuationOptions{}.noise_tol);
  CHECK(br.end_reason == "left the parameter range");
  REQUIRE(br.points.size() > 5);
  // The residual's noise over (1 - multiplier) = 60 is the error it leaves on x: 4e-10, and
  // the corrector stops a few of those off.
  for (const auto& p : br.points) CHECK_NEAR(p.x[0], 2 * p.lambda, 0.0, 5e-9);
  // The control: a floor of 60 x 2e-10 = 1.2e-8, below the noise, ends the branch.
  CHECK(noisy_branch(map, 2e-10).end_reason != "left the parameter range");
}

}  // TEST_SUITE
