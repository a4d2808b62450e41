// Border collisions that a branch goes through (the map continuous, its Jacobian jumps, the event
// signature unchanged) and branch ends where the map jumps, followed onto the orbit beyond.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "bifurcation/analysis.hpp"
#include "bifurcation/continuation.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/pd_boundary.hpp"
#include "bifurcation/shooting.hpp"
#include "tests/bifurcation/test_maps.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::bifurcation;
using vibrocoat::hybrid::models::DrumTabletParams;
using vibrocoat::hybrid::models::MuInfImpact;

namespace {

/// x' = lambda + a x (x < 0), lambda + b x (x >= 0): continuous, one signature on both pieces,
/// its decision quantity x. Fixed points lambda / (1 - a) for lambda < 0 and lambda / (1 - b)
/// for lambda > 0 (a, b < 1): a border collision at lambda = 0 where the multiplier jumps from
/// a to b.
class KinkMap final : public PoincareMap {
 public:
  KinkMap(double a, double b) : a_(a), b_(b) {}
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "lambda"; }
  std::string description() const override { return "piecewise-linear kink map"; }
  MapStep step(const Vec& x, double lambda, const MapRequest& q) const override {
    MapStep s;
    const double slope = x[0] < 0 ? a_ : b_;
    s.x = Vec::Constant(1, lambda + slope * x[0]);
    s.signature.push_back('K');  // (GCC 12 -Wrestrict false positive on = "x")
    s.decisions = {{PointType::BorderCollision, "x = 0", x[0], Tangency::None}};
    if (q.boundaries) s.boundaries = s.decisions;
    if (q.jacobian) {
      s.jacobian = Mat::Constant(1, 1, slope);
      s.dparam = Vec::Constant(1, 1.0);
    }
    return s;
  }

 private:
  double a_, b_;
};

/// A scratch map with the Coulomb impact reset at its heart: x' = x / 2 + c(lambda - x) / 4 with
/// c = coulomb_impact(v_t, P = 1, mu = 1/2) (the model's own function), signature "S" where the
/// impact sticks (|v_t| <= mu P) and "P" where it slips through, decision |v_t| - mu P. Closed
/// form: x* = 0 (multiplier 1/2) for lambda <= 1/2, x* = (lambda - 1/2) / 3 (multiplier 1/4)
/// beyond; the border collision at lambda = 1/2.
class CoulombScratchMap final : public PoincareMap {
 public:
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "lambda"; }
  std::string description() const override { return "Coulomb impact scratch map"; }
  MapStep step(const Vec& x, double lambda, const MapRequest& q) const override {
    const double v_t = lambda - x[0], margin = std::abs(v_t) - 0.5;
    MapStep s;
    s.x = Vec::Constant(1, 0.5 * x[0] + 0.25 * vibrocoat::hybrid::models::coulomb_impact(v_t, 1, 0.5));
    s.signature.push_back(margin <= 0 ? 'S' : 'P');
    s.decisions = {{PointType::BorderCollision, "impact where |v_t| = mu P", margin, Tangency::None}};
    if (q.boundaries) s.boundaries = s.decisions;
    if (q.jacobian) {
      s.jacobian = Mat::Constant(1, 1, margin <= 0 ? 0.5 : 0.25);
      s.dparam = Vec::Constant(1, margin <= 0 ? 0.0 : 0.25);
    }
    return s;
  }
};

DrumTabletParams limit_rule() {
  DrumTabletParams p;  // a/R 0.03, psi* = 0, e = 0
  p.mu_inf_impact = MuInfImpact::Limit;
  return p;
}

/// The multiplier of the period-1 orbit nearest -1 from central differences of the map (step
/// 1e-6 in phase and dpsi/dt), the orbit itself solved by Newton at Fr: no saltation matrix.
double difference_multiplier(const PoincareMap& map, const Vec& guess, double fr) {
  const PeriodicOrbit o = find_periodic_orbit(map, guess, fr, 1);
  REQUIRE(o.converged);
  Mat j(2, 2);
  for (int c = 0; c < 2; ++c) {
    Vec column;
    REQUIRE(testing::map_difference(map, o.x, fr, c, 1e-6, o.signature, column));
    j.col(c) = column;
  }
  Eigen::EigenSolver<Mat> es(j, false);
  double best = 0;
  for (int i = 0; i < 2; ++i)
    if (std::abs(es.eigenvalues()[i].imag()) == 0 &&
        std::abs(es.eigenvalues()[i].real() + 1) < std::abs(best + 1))
      best = es.eigenvalues()[i].real();
  return best;
}

/// The period (1 or 2, 0 otherwise) of the attractor reached from x0 at Fr after `transient`
/// returns, to 1e-9: the map iterated, nothing else.
int simulated_period(const PoincareMap& map, Vec x, double fr, int transient) {
  for (int i = 0; i < transient; ++i) x = map.step(x, fr, {}).x;
  const Vec x1 = map.step(x, fr, {}).x, x2 = map.step(x1, fr, {}).x;
  if (angle_difference(map, x1, x).lpNorm<Eigen::Infinity>() < 1e-9) return 1;
  if (angle_difference(map, x2, x).lpNorm<Eigen::Infinity>() < 1e-9) return 2;
  return 0;
}

}  // namespace

TEST_SUITE("bifurcation") {

// Proves: where the map is continuous but its slope jumps with the signature unchanged, the
// branch is continued through the kink, which is recorded as a converged border collision at
// the closed-form lambda = 0 with the multiplier's jump across -1 (0.5 -> -2), and the points
// beyond lie on the closed-form fixed point lambda / (1 - b).
TEST_CASE("continuation goes through a continuous border collision of one signature and "
          "records it at the closed form") {
  const KinkMap map(0.5, -2.0);
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, -1.0), -0.5, 1);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = -0.5;
  o.lambda_max = 0.5;
  const Branch br = continue_branch(map, start, o);
  CAPTURE(br.end_reason);
  CHECK(br.end_reason == "left the parameter range");
  REQUIRE(br.special.size() == 1);
  const SpecialPoint& bc = br.special.front();
  CHECK(bc.type == PointType::BorderCollision);
  CHECK_FALSE(bc.ends_branch);
  CHECK(bc.converged);
  CHECK(bc.event == "x = 0");
  CHECK(bc.jump == MultiplierJump::AcrossMinusOne);
  // Bisection to locate_tol (1e-10) on a branch of slope dx/dlambda = 2 and 1/3.
  CHECK_NEAR(bc.lambda, 0.0, 0.0, 1e-9);
  int beyond = 0;
  for (const auto& p : br.points) {
    if (p.lambda <= 1e-3) continue;
    ++beyond;
    CHECK_NEAR(p.x[0], p.lambda / 3.0, 0.0, 1e-12);
  }
  CHECK(beyond >= 3);
}

// Proves: the `limit` rule's period-1 branch from Fr 3.55 ends at 3.6041853753 at a jump, not a
// continuous border collision: the landing there has N_rest = +0.0585 g, so on N_slide(w) = 0
// the tablet rests on one side (lift-off later, dpsi/dt 0) and relaunches at once with the kept
// w = -1.125 rad/s on the other, and the map at the end's orbit point moves by that w across
// the bracket (a continuous map would move by O(bracket)).
TEST_CASE("drum frozen map, limit: the period-1 orbit's end at Fr 3.6042 is a jump of the map "
          "by the landing's kept tangential speed") {
  const DrumFrozenMap map(limit_rule(), DrumParameter::Fr);
  const PeriodicOrbit seed = settle_on_orbit(map, (Vec(2) << 0.5, 0.0).finished(), 3.55, 200);
  REQUIRE(seed.converged);
  const SpecialPoint end = testing::solved_branch_end(map, seed, 3.5, 3.7, +1,
                                                     PointType::BorderCollision, "N_slide = 0");
  CHECK_NEAR(end.lambda, 3.6041853753, 0.0, 1e-9);  // the located end of the README table
  const MapStep rest = map.step(end.x, end.lambda_lo - 1e-9, {});
  const MapStep relaunch = map.step(end.x, end.lambda_hi + 1e-9, {});
  CHECK(rest.signature == "ISL");
  CHECK(relaunch.signature == "IR");
  CHECK_NEAR(rest.x[1], 0.0, 0.0, 1e-12);
  CHECK_NEAR(relaunch.x[1], -1.1253, 0.0, 1e-3);
}

// Proves: beyond that jump the analysis follows the system onto the period-1 orbit it jumps to
// (the relaunching one, phase 0.51 at Fr 3.605, which coexists with the resting one from
// 3.2975), continues it past 3.6042 and locates its period doubling at 3.7282616859; the
// multiplier of the map's own central differences (no saltation matrix) passes -1 there to
// 2e-7 in Fr, and the map iterated 3000 times has period 1 below and 2 above.
TEST_CASE("drum frozen map, limit: the orbit beyond the jump at Fr 3.6042 is continued to its "
          "period doubling, checked by differences of the map and by simulation") {
  const DrumFrozenMap map(limit_rule(), DrumParameter::Fr);
  const PeriodicOrbit seed = settle_on_orbit(map, (Vec(2) << 0.5, 0.0).finished(), 3.55, 200);
  REQUIRE(seed.converged);
  ContinuationOptions co;
  co.lambda_min = 3.2;
  co.lambda_max = 3.8;
  const Branch resting = continue_branch(map, seed, co);
  const SpecialPoint* end = testing::branch_end(resting);
  REQUIRE(end != nullptr);
  CHECK(end->beyond == +1);
  AnalysisOptions ao;
  ao.from = co.lambda_min;
  ao.to = co.lambda_max;
  const PeriodicOrbit next = attractor_beyond(map, *end, ao);
  REQUIRE(next.converged);
  CHECK(next.period == 1);
  CHECK(next.signature == "IR");
  CHECK(next.lambda > end->lambda);
  CHECK_NEAR(next.x[0], 0.5117, 0.0, 2e-3);  // the relaunching orbit, not the resting one
  co.direction = +1;
  const Branch up = continue_branch(map, next, co);
  const SpecialPoint* pd = testing::first_of(up, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  CHECK(pd->converged);
  CHECK(pd->period == 1);
  CHECK_NEAR(pd->lambda, 3.7282616859, 0.0, 1e-9);
  // Independent: the differenced multiplier at pd -+ 1e-4, its zero of m + 1 interpolated
  // (curvature of m over 2e-4 and the differences' O(h^2) give <= 1e-7 in Fr).
  const double lo = pd->lambda - 1e-4, hi = pd->lambda + 1e-4;
  const double m_lo = difference_multiplier(map, pd->x, lo);
  const double m_hi = difference_multiplier(map, pd->x, hi);
  CHECK(m_lo > -1.0);
  CHECK(m_hi < -1.0);
  const double crossing = lo + (hi - lo) * (-1.0 - m_lo) / (m_hi - m_lo);
  MESSAGE("PD located at ", fmt::format("{:.10f}", pd->lambda), "; differenced multiplier ",
          m_lo, " / ", m_hi, " at -+1e-4, through -1 at ", fmt::format("{:.10f}", crossing));
  CHECK_NEAR(crossing, pd->lambda, 0.0, 2e-7);
  // Simulation 5e-3 on either side (multiplier -0.99 below: 3000 returns settle to 1e-13).
  Vec x = pd->x;
  x[0] += 1e-3;
  CHECK(simulated_period(map, x, pd->lambda - 5e-3, 3000) == 1);
  CHECK(simulated_period(map, x, pd->lambda + 5e-3, 3000) == 2);
  // Down from the jump, the relaunching orbit ends at its own start decision: the admission at
  // psi* on N_slide(u) = 0 (it relaunches at once above, rests below), solved.
  co.direction = -1;
  const Branch down = continue_branch(map, next, co);
  const SpecialPoint* low = testing::branch_end(down);
  REQUIRE(low != nullptr);
  CHECK(low->converged);
  CHECK(low->event.find("start at psi* where N_slide = 0") != std::string::npos);
  CHECK_NEAR(low->lambda, 3.2975087782, 0.0, 1e-9);
}

// Proves: on a scratch map whose only non-smoothness is the model's Coulomb impact reset, the
// stick/slip surface |v_t| = mu P is located at its closed form lambda = 1/2 (to 1e-9) as a
// border collision named by that quantity, the branch goes through it (not an end), and the
// points beyond lie on the slipping side's closed-form fixed point.
TEST_CASE("continuation locates the stick/slip surface of a Coulomb impact on a scratch map at "
          "its closed form and goes through it") {
  const CoulombScratchMap map;
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, 0.1), 0.0, 1);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = 0.0;
  o.lambda_max = 1.5;
  const Branch br = continue_branch(map, start, o);
  CAPTURE(br.end_reason);
  CHECK(br.end_reason == "left the parameter range");
  REQUIRE(br.special.size() == 1);
  const SpecialPoint& bc = br.special.front();
  CHECK(bc.type == PointType::BorderCollision);
  CHECK_FALSE(bc.ends_branch);
  CHECK(bc.converged);
  CHECK(bc.signature_before == "S");
  CHECK(bc.signature_after == "P");
  CHECK(bc.event == "impact where |v_t| = mu P");
  CHECK_NEAR(bc.lambda, 0.5, 0.0, 1e-9);
  int beyond = 0;
  for (const auto& p : br.points) {
    if (p.lambda <= 0.51) continue;
    ++beyond;
    CHECK_NEAR(p.x[0], (p.lambda - 0.5) / 3.0, 0.0, 1e-12);
    CHECK_NEAR(p.multipliers.front().real(), 0.25, 0.0, 1e-12);
  }
  CHECK(beyond >= 3);
}

}  // TEST_SUITE
