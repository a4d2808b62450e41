// The finite-mu frozen-position map (MODEL.md): continuation in the friction and the flat-wall
// limit, where the normal motion does not feel friction.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bifurcation/analysis.hpp"
#include "bifurcation/continuation.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/pd_boundary.hpp"
#include "bifurcation/shooting.hpp"
#include "tests/bifurcation/test_maps.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::bifurcation;
using vibrocoat::hybrid::models::DrumTabletParams;
using vibrocoat::hybrid::models::ImpactFriction;

namespace {

Vec rest_start() {
  Vec x(2);
  x << 0.5, 0.0;
  return x;
}

/// The first period doubling from the resting orbit at Fr 2 (Fr 1.5-6) at one a/R and mu.
BoundaryPoint doubling_from_fr2(double a_over_R, double mu) {
  const MapFamily family = [mu](double a_over_r) {
    DrumTabletParams p;
    p.a_over_R = a_over_r;
    p.mu = mu;
    p.impact_friction = ImpactFriction::Kept;  // the reference was measured with the article's rule
    return std::unique_ptr<PoincareMap>(new DrumFrozenMap(p, DrumParameter::Fr));
  };
  ContinuationOptions o;
  o.lambda_min = 1.5;
  o.lambda_max = 6;
  const auto b = period_doubling_boundary(family, {a_over_R}, rest_start(), 2.0, 50, o);
  REQUIRE(b.size() == 1);
  return b[0];
}

}  // namespace

TEST_SUITE("bifurcation") {

// Proves: the branch continued in mu passes through the orbits that Newton shooting finds on
// its own at each mu from a perturbed guess (two solvers on the same map, no shared steps).
TEST_CASE("drum frozen map: continuation in mu reproduces pointwise Newton solutions") {
  for (double fr : {2.5, 3.5}) {
    DrumTabletParams p;
    p.Fr = fr;
    p.mu = 0.3;
    DrumFrozenMap map(p, DrumParameter::Mu);
    const PeriodicOrbit start = settle_on_orbit(map, rest_start(), 0.3, 50);
    REQUIRE(start.converged);
    ContinuationOptions o;
    o.lambda_min = 0.2;
    o.lambda_max = 1.2;
    o.ds_max = 0.05;
    const Branch br = continue_branch(map, start, o);
    CAPTURE(fr);
    CAPTURE(br.end_reason);
    REQUIRE(br.points.size() > 5);
    CHECK(br.points.back().lambda > 0.6);
    int checked = 0;
    for (size_t i = 0; i < br.points.size(); i += std::max<size_t>(1, br.points.size() / 6)) {
      const BranchPoint& b = br.points[i];
      Vec guess = b.x;
      guess[0] += 0.01;
      const PeriodicOrbit o1 = find_periodic_orbit(map, guess, b.lambda, br.period);
      CAPTURE(b.lambda);
      REQUIRE(o1.converged);
      // Both solve P(x) = x to 1e-11 (continuation) and 1e-12 (shooting); a multiplier below 1
      // in modulus keeps the orbits within ~1e-10 of each other.
      CHECK_NEAR(wrap_pi(o1.x[0] - b.x[0]), 0.0, 0.0, 1e-9);
      CHECK_NEAR(o1.x[1], b.x[1], 0.0, 1e-9 * (1 + std::abs(b.x[1])));
      ++checked;
    }
    CHECK(checked >= 4);
  }
}

// Proves MODEL.md's claim: on the flat wall (a/R -> 0) the normal motion does not feel friction,
// so the finite-mu period doubling is the mu-independent sqrt(4 + pi^2) of the inelastic ball.
TEST_CASE("drum frozen map: near the flat wall the finite-mu period doubling does not move with "
          "mu") {
  const double flat = std::sqrt(4 + std::numbers::pi * std::numbers::pi);
  std::vector<double> at;
  for (double mu : {0.2, 0.9}) {
    const BoundaryPoint b = doubling_from_fr2(1e-3, mu);
    REQUIRE(b.found);
    at.push_back(b.lambda);
    // The drum's curvature moves it by O(a/R) (1e-3 at a/R 0.01 for mu 0.4, measured).
    CHECK_NEAR(b.lambda, flat, 0.0, 5e-4);
  }
  CHECK_NEAR(at[0], at[1], 0.0, 1e-4);
}

// Proves: at a/R 0.03 the primary branch from the resting orbit at Fr 2 reaches its doubling
// across the border collisions on the way (2.19, 2.62, 3.30: the PD boundary's path), and the
// doubling does not move with mu (its orbit impacts and relaunches at once, never sliding):
// mu 0.2, 0.4, 0.9 give one Fr, docs/bifurcation.md's 3.72826169.
TEST_CASE("drum frozen map, a/R 0.03: the period doubling from Fr 2 is at Fr 3.72826169 for mu "
          "0.2, 0.4 and 0.9") {
  std::vector<double> at;
  for (double mu : {0.2, 0.4, 0.9}) {
    CAPTURE(mu);
    const BoundaryPoint b = doubling_from_fr2(0.03, mu);
    REQUIRE(b.found);
    CHECK(b.type == PointType::PeriodDoubling);
    at.push_back(b.lambda);
  }
  // Each located to 1e-10 (locate_tol); docs/bifurcation.md prints 8 decimals.
  CHECK_NEAR(at[0], at[1], 0.0, 1e-9);
  CHECK_NEAR(at[2], at[1], 0.0, 1e-9);
  CHECK_NEAR(at[1], 3.72826169, 0.0, 1e-8);
}

}  // TEST_SUITE

TEST_SUITE("bifurcation") {

// Proves: the finite-mu period doubling is what direct simulation sees: the attractor has period
// 1 just below it and period 2 just above (no continuation involved in the simulated periods).
TEST_CASE("drum frozen map, mu 0.4: the period doubling is confirmed by simulation on both "
          "sides") {
  DrumTabletParams p;
  p.mu = 0.4;
  p.impact_friction = ImpactFriction::Kept;  // the reference was measured with the article's rule
  DrumFrozenMap map(p, DrumParameter::Fr);
  const PeriodicOrbit start = settle_on_orbit(map, rest_start(), 3.5, 50);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = 3.5;
  o.lambda_max = 3.8;
  const Branch br = continue_branch(map, start, o);
  const SpecialPoint* pd = nullptr;
  for (const auto& sp : br.special)
    if (sp.type == PointType::PeriodDoubling) pd = &sp;
  REQUIRE(pd != nullptr);
  // Measured with `vibrocoat bifurcation --mu 0.4` (a/R 0.03, psi* = 0); the orbit relaunches
  // at its impact ("IR"), so friction never acts on it.
  CHECK_NEAR(pd->lambda, 3.72826169, 0.0, 1e-7);
  AnalysisOptions ao;
  const SimulatedSides sim = simulate_both_sides(map, *pd, ao);
  CHECK(sim.period_below == 1);
  CHECK(sim.period_above == 2);
  CHECK(sim.confirmed);
}

// Proves: at mu 0.4 (a/R 0.03) the period-1 orbit just above Fr 1 (it slides, reversing, then
// lifts off) ends at a solved grazing: the lift-off guard N of its first slide touches 0 at a
// minimum, so an earlier lift-off appears and the map jumps; the located Fr is where the
// attractor simulated from that orbit stops having period 1 (bisection on direct iteration).
TEST_CASE("drum frozen map, mu 0.4: the period-1 branch near Fr 1 ends at a solved grazing of "
          "the first slide's lift-off where simulation loses period 1") {
  DrumTabletParams p;
  p.mu = 0.4;
  const DrumFrozenMap map(p, DrumParameter::Fr);
  Vec x(2);
  x << 1.4762318, 0.31909945;
  const PeriodicOrbit start = find_periodic_orbit(map, x, 1.0015619, 1);
  REQUIRE(start.converged);
  const SpecialPoint end =
      testing::solved_branch_end(map, start, 1.0, 1.003, +1, PointType::Grazing,
                                 "slide guard 'liftoff' touches 0 at an extremum");
  // The quantity falls by ~10 per unit Fr: at the bracket's side at most ~1e-8.
  CHECK(std::abs(end.boundary_residual) < 1e-7);
  // 20 returns of transient: the multiplier 0.027 leaves 1e-31 of the start.
  const double simulated =
      testing::simulated_period_switch(map, end.x, 1, 1.0018, 1.00186, 20);
  // The tangency to its bracket (1e-9), the bisection to 1e-12.
  CHECK_NEAR(end.lambda, simulated, 0.0, 2e-9);
}

// Proves: with mu = inf and `limit`, the period-1 branch ends at a solved border collision at
// Fr 3.60419: its landing reaches N_slide = 0 (slide or relaunch), the quantity driven to 0
// (before the one-sided dP/dFr it was left at 1-3e-6 g by a difference straddling the jump),
// at the Fr where the attractor simulated from that orbit jumps (from the sliding orbit at
// phase 0.315 to the relaunching one at 0.511, both period 1).
TEST_CASE("drum frozen map, limit: the period-1 branch ends at a solved landing on N_slide = 0 "
          "where the simulated attractor jumps") {
  DrumTabletParams p;
  p.mu_inf_impact = vibrocoat::hybrid::models::MuInfImpact::Limit;
  const DrumFrozenMap map(p, DrumParameter::Fr);
  const PeriodicOrbit seed = settle_on_orbit(map, rest_start(), 3.55, 200);
  REQUIRE(seed.converged);
  const SpecialPoint end = testing::solved_branch_end(map, seed, 3.5, 3.7, +1,
                                                     PointType::BorderCollision, "N_slide = 0");
  CHECK(std::abs(end.boundary_residual) < 1e-8);  // slope ~3 per unit Fr times the bracket
  const double simulated = testing::simulated_period_switch(map, end.x, 1, 3.59, 3.62, 100, 0.05);
  CHECK_NEAR(end.lambda, simulated, 0.0, 2e-9);
}

// Proves: at mu 0.4 (a/R 0.03) the period-1 branch followed down from Fr 1.0171 ends at a solved
// tangency: the landing on N_slide = 0, where the slide that the landing starts has its lift-off
// guard at 0 with zero rate (one point, three quantities: the landing's N_slide, the slide's
// lift-off guard at its start, that guard's tangency; the locator names it by the one whose
// extrapolated zero comes first, which the event times' last bits decide), and the directly
// simulated map
// at the located orbit, bisected in Fr at that fixed state, changes there: the return lasts 1.985
// cycles instead of 1 (since the event layer certifies each root as its sample's first; it took
// a later crossing before and read IR, 0.011 cycles, beyond the same Fr 1.0170464558).
TEST_CASE("drum frozen map, mu 0.4: the period-1 branch near Fr 1.017 ends at a solved grazing "
          "of its lift-off where the directly simulated map changes its events") {
  DrumTabletParams p;
  p.mu = 0.4;
  const DrumFrozenMap map(p, DrumParameter::Fr);
  const PeriodicOrbit start =
      find_periodic_orbit(map, (Vec(2) << 1.5014791799, 1.19560236172).finished(), 1.01710101572, 1);
  REQUIRE(start.converged);
  const SpecialPoint end = testing::solved_branch_end(
      map, start, 1.0169, 1.0172, -1,
      {{PointType::Grazing, "'liftoff' becomes tangent"},
       {PointType::BorderCollision, "landing where N_slide = 0"},
       {PointType::BorderCollision, "guard 'liftoff' starts at 0"}});
  std::string sides;
  const double change =
      testing::fixed_state_switch(map, end.x, 1, end.lambda_hi, end.lambda_lo - 1e-7, &sides);
  CAPTURE(sides);
  CHECK(sides.rfind("IVVL (1.000000) -> IVVL (1.98", 0) == 0);
  // The bracket (3e-11); the orbit's error (noise floor 1e-8 x 212 of multiplier) moves the
  // border by that over the slope of the quantity (7.8e3 per unit Fr) times its gradient (~1).
  CHECK_NEAR(end.lambda, change, 0.0, 2e-8);
}

}  // TEST_SUITE
