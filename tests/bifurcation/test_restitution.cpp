// e > 0: the drum's impact-section map (MODEL.md) against the flat-wall bouncing ball.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "bifurcation/continuation.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/flat_wall.hpp"
#include "bifurcation/shooting.hpp"
#include "tests/bifurcation/test_maps.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::bifurcation;
using vibrocoat::hybrid::models::DrumKinematics;
using vibrocoat::hybrid::models::DrumTabletParams;

TEST_SUITE("bifurcation") {

// Proves: near the flat wall (a/R 1e-4, psi* = 0) the impact map's period-1 bouncing orbit
// doubles where the exact bouncing-ball formula says, Gamma = sqrt((pi (1-e)/(1+e))^2 +
// (2 (1+e^2)/(1+e)^2)^2), for e = 0.2, 0.5, 0.8 (the continuation uses the saltation-chain
// Jacobian through rebounds; the formula shares no code with it).
TEST_CASE("drum impact map: the period-1 bouncing orbit doubles at the flat-wall formula for "
          "e = 0.2, 0.5, 0.8") {
  const double pi = std::numbers::pi;
  for (double e : {0.2, 0.5, 0.8}) {
    const double exists = pi * (1 - e) / (1 + e);
    const double k = 2 * (1 + e * e) / ((1 + e) * (1 + e));
    const double pd = std::sqrt(exists * exists + k * k);
    DrumTabletParams p;
    p.a_over_R = 1e-4;
    p.restitution = e;
    DrumFrozenMap map(p, DrumParameter::Fr);
    // Start between existence and doubling: the flat ball's orbit has cos(phi) = exists / Gamma
    // (sin > 0, the stable one) and rebound speed 2 pi e / (1 + e) g / omega.
    const double gamma = 0.5 * (std::max(exists, 1e-3) + pd);
    const DrumKinematics kin(p.R, p.a_over_R, gamma, p.g);
    Vec guess(2);
    guess << std::acos(exists / gamma), 2 * pi * e / (1 + e) * p.g / kin.omega();
    const PeriodicOrbit start = find_periodic_orbit(map, guess, gamma, 1);
    CAPTURE(e);
    REQUIRE(start.converged);
    ContinuationOptions o;
    o.lambda_min = 0.5 * gamma;
    o.lambda_max = pd + 0.3;
    const Branch br = continue_branch(map, start, o);
    const SpecialPoint* found = nullptr;
    for (const auto& sp : br.special)
      if (sp.type == PointType::PeriodDoubling) found = &sp;
    REQUIRE(found != nullptr);
    // The drum's curvature and the rotation of gravity move it by O(a/R) = 1e-4 (relative).
    CHECK_NEAR(found->lambda, pd, 1e-3, 0.0);
  }
}

// Proves: the impact map's saltation-chain Jacobian (rebound flights, lift-offs, captures)
// equals central differences of the simulated map; a rebound slower than the capture speed
// (1e-6 m/s) is met, so the capture event's saltation is among those checked, and so is a
// lift-off (returns started at rest, vn = 0).
TEST_CASE("drum impact map: the saltation-chain Jacobian agrees with differences of the "
          "simulated map") {
  int compared = 0;
  std::set<char> seen;
  for (double e : {0.3, 0.6}) {
    DrumTabletParams p;
    p.restitution = e;
    p.mu = 0.4;
    DrumMapOptions tight;
    tight.rtol = 1e-12;
    tight.atol = 1e-14;
    DrumFrozenMap map(p, DrumParameter::Fr, tight);
    for (double fr : {2.0, 3.0}) {
      for (double phase : {0.5, 1.5, 4.0}) {
        for (double vn : {0.0, 3e-6, 0.02, 0.1}) {
          Vec x(3);
          x << phase, vn, 0.5;
          MapRequest jac;
          jac.jacobian = true;
          MapStep s;
          try {
            s = map.step(x, fr, jac);
          } catch (const MapError&) {
            continue;
          }
          for (int j = 0; j < 3; ++j) {
            const double h = (j == 1 ? 1e-7 : 1e-5) * std::max(1.0, std::abs(x[j]));
            Vec col;
            if (!vibrocoat::bifurcation::testing::map_difference(map, x, fr, j, h, s.signature, col)) continue;
            CAPTURE(e);
            CAPTURE(fr);
            CAPTURE(phase);
            CAPTURE(vn);
            CAPTURE(j);
            CAPTURE(s.signature);
            // As for the lift-off map: tolerance noise / h ~1e-7 of the column's scale.
            const double scale = 1 + col.cwiseAbs().maxCoeff();
            for (int i = 0; i < 3; ++i) CHECK_NEAR(s.jacobian(i, j), col[i], 0.0, 1e-5 * scale);
            ++compared;
            for (char c : s.signature) seen.insert(c);
          }
        }
      }
    }
  }
  CHECK(compared > 20);
  for (char c : std::string("ICL")) {
    CAPTURE(c);
    CHECK(seen.count(c) == 1);
  }
}

// Proves: with e = 0.5 (a/R 0.03, mu = inf) the period-4 chattering orbit just above Fr 1
// (lift-off and impact, two rebounds, a capture) ends at a solved border collision: a rebound
// leaves at the capture speed, the rebound speed minus the capture speed driven to 0 (this
// needs dP/dFr one-sided next to the signature change: the central one left it unresolved),
// at the Fr where the attractor simulated from that orbit stops having period 4 (bisection on
// direct iteration of the map, sharing neither the shooting nor the continuation).
TEST_CASE("drum impact map, e = 0.5: the period-4 chattering orbit near Fr 1 ends at a solved "
          "rebound at the capture speed where simulation loses period 4") {
  DrumTabletParams bouncing;
  bouncing.restitution = 0.5;
  const DrumFrozenMap map(bouncing, DrumParameter::Fr);
  // The orbit at Fr 1 (impact phase, rebound speed 0 after the capture), from a continuation.
  const PeriodicOrbit at_fr1 =
      find_periodic_orbit(map, (Vec(2) << 1.6845682628, 0.0).finished(), 1.0, 4);
  REQUIRE(at_fr1.converged);
  const double located = testing::solved_branch_end(map, at_fr1, 0.9999, 1.0002, +1,
                                                    PointType::BorderCollision, "capture speed")
                             .lambda;
  // The tangency to its bracket (1e-9), the bisection to 1e-12.
  CHECK_NEAR(located, testing::simulated_period_switch(map, at_fr1.x, 4, 1.00004, 1.00006, 100),
             0.0, 2e-9);
}

// Proves: with e = 0.5 (a/R 0.03, mu = inf) the stable period-7 bouncing orbit ends at a solved
// grazing at Fr 3.6756966: the gap minimum of one of its flights touches the wall (guard and
// rate both 0), where that near miss turns into a tangent impact (captured at once, relaunched)
// a cycle before the old landing, so the impact-section map jumps with the event sequence
// unchanged before; the located Fr is where the attractor simulated from that orbit stops
// having period 7 near it (bisection on direct iteration of the map). Before dP/dFr was taken
// one-sided at such a same-signature jump, the central difference straddled it and this end
// was an unlocated jump.
TEST_CASE("drum impact map, e = 0.5: the stable period-7 orbit ends at a solved grazing of a "
          "flight's gap minimum where simulation loses it") {
  DrumTabletParams bouncing;
  bouncing.restitution = 0.5;
  const DrumFrozenMap map(bouncing, DrumParameter::Fr);
  // The orbit at Fr 3.675 (impact phase, rebound speed), from a continuation.
  const PeriodicOrbit start =
      find_periodic_orbit(map, (Vec(2) << 5.94372292275, 0.0295993781051).finished(), 3.675, 7);
  REQUIRE(start.converged);
  const SpecialPoint end = testing::solved_branch_end(
      map, start, 3.674, 3.677, +1, PointType::Grazing, "'impact' touches 0 at an extremum");
  // 308 returns (44 periods): the multiplier 0.47 per period leaves 1e-14 of the start; the
  // attractor is then compared with the start at the same point of its period.
  const double simulated =
      testing::simulated_period_switch(map, start.x, 7, 3.6755, 3.6760, 292, 0.02);
  // The tangency to its bracket (1e-9), the bisection to 1e-12.
  CHECK_NEAR(end.lambda, simulated, 0.0, 2e-9);
}

// Proves: the unstable period-2 bouncing orbit (multiplier -188) ends at a solved grazing at Fr
// 6.06463: at the located orbit the directly simulated map, bisected in Fr, jumps there (its
// 1.5-cycle flight gains a tangent impact at its gap minimum 1.2 cycles earlier, captured and
// relaunched: I -> ICR), so the end is a true discontinuity of the impact-section map caused by
// the grazing, not a corrector failure.
TEST_CASE("drum impact map, e = 0.5: the unstable period-2 orbit ends at a solved grazing where "
          "the directly simulated map jumps") {
  DrumTabletParams bouncing;
  bouncing.restitution = 0.5;
  const DrumFrozenMap map(bouncing, DrumParameter::Fr);
  const PeriodicOrbit start =
      find_periodic_orbit(map, (Vec(2) << 5.10252564511, 0.260806091346).finished(), 6.0617, 2);
  REQUIRE(start.converged);
  const SpecialPoint end = testing::solved_branch_end(
      map, start, 6.05, 6.07, +1, PointType::Grazing, "'impact' touches 0 at an extremum");
  std::string sides;
  const double jump =
      testing::fixed_state_switch(map, end.x, 2, end.lambda_lo, end.lambda_hi + 1e-7, &sides);
  CAPTURE(sides);
  CHECK(sides.rfind("I|I (2.000000) -> ICR|RI (1.43", 0) == 0);
  // The bracket (1e-9) and the orbit's error (1e-11 times the multiplier 188) in Fr.
  CHECK_NEAR(end.lambda, jump, 0.0, 2e-9);
}

// The continuation in e at a fixed Fr (DrumParameter::Restitution, FlatImpactMap::in_restitution).
namespace {

/// Gamma at which the flat ball's period-1 orbit doubles (MODEL.md, the closed form).
double flat_doubling_gamma(double e) {
  const double a = std::numbers::pi * (1 - e) / (1 + e), b = 2 * (1 + e * e) / ((1 + e) * (1 + e));
  return std::sqrt(a * a + b * b);
}

/// The first period doubling of the branch continued from `start` over [lo, hi], located.
SpecialPoint first_doubling(const PoincareMap& map, const PeriodicOrbit& start, double lo,
                            double hi) {
  ContinuationOptions co;
  co.lambda_min = lo;
  co.lambda_max = hi;
  const Branch br = continue_branch(map, start, co);
  for (const auto& sp : br.special)
    if (sp.type == PointType::PeriodDoubling) {
      CHECK(sp.converged);
      return sp;
    }
  FAIL("no period doubling on the branch");
  return {};
}

/// The map's dP/dlambda at x against its central difference with step h, to `tol` of the
/// column's scale.
void check_dparam(const PoincareMap& map, const Vec& x, double lambda, double h, double tol) {
  MapRequest jac;
  jac.jacobian = true;
  const MapStep s = map.step(x, lambda, jac);
  REQUIRE(s.dparam.size() == x.size());
  const Vec d = angle_difference(map, map.step(x, lambda + h, {}).x,
                                 map.step(x, lambda - h, {}).x) / (2 * h);
  const double scale = 1 + d.cwiseAbs().maxCoeff();
  for (int i = 0; i < x.size(); ++i) CHECK_NEAR(s.dparam[i], d[i], 0.0, tol * scale);
  CHECK(std::abs(s.dparam[0]) < 1e-12);  // the impact's phase does not feel e
}

}  // namespace

// Proves: continued in e at the fixed Gamma = sqrt((pi/3)^2 + (10/9)^2) (the closed-form
// doubling Gamma of e = 1/2), the flat ball's period-1 bouncing orbit doubles at e = 1/2; and
// the map's dP/de = (0, impact speed) equals central differences of the map in e.
TEST_CASE("flat impact map in e: the period-1 orbit doubles at e = 1/2 at the closed form's "
          "Gamma for e = 1/2, and dP/de equals differences in e") {
  const double gamma = flat_doubling_gamma(0.5);
  const FlatImpactMap map = FlatImpactMap::in_restitution(gamma);
  CHECK(map.parameter_name() == "restitution");
  // It exists from e = (pi - Gamma) / (pi + Gamma) = 0.346 and is stable until the doubling.
  const PeriodicOrbit start = find_periodic_orbit(map, flat_bouncing_orbit(0.4, gamma), 0.4, 1);
  REQUIRE(start.converged);
  CHECK_NEAR(start.x[0], flat_bouncing_orbit(0.4, gamma)[0], 0.0, 1e-12);
  for (double e : {0.4, 0.45}) {
    const PeriodicOrbit o = find_periodic_orbit(map, flat_bouncing_orbit(e, gamma), e, 1);
    REQUIRE(o.converged);
    // Exact map: round-off ~1e-16 / h = 1e-10, truncation ~h^2 of an O(1) curvature.
    check_dparam(map, o.x, e, 1e-6, 1e-8);
  }
  const SpecialPoint pd = first_doubling(map, start, 0.4, 0.7);
  // The bracket is 1e-10 (locate_tol); the closed form's Gamma is exact.
  CHECK_NEAR(pd.lambda, 0.5, 0.0, 1e-9);
  CHECK_NEAR(pd.multiplier.real(), -1.0, 0.0, 1e-6);
}

// Proves: the drum's impact map continued in e at the Fr where its e = 0.5 run (continued in
// Fr) doubles meets that doubling at e = 0.5: two continuations in different parameters, one
// point; and its dP/de, taken from the impact reset alone, equals central differences of the
// whole simulated map in e (e acts only in the return's one impact).
TEST_CASE("drum impact map: the continuation in e at the e = 0.5 run's doubling Fr meets it at "
          "e = 0.5, and dP/de from the reset equals differences of the map") {
  DrumTabletParams p;  // a/R 0.03, mu = inf, stick
  p.restitution = 0.5;
  p.Fr = 1.6;
  const DrumFrozenMap in_fr(p, DrumParameter::Fr);
  const PeriodicOrbit at_fr = find_periodic_orbit(in_fr, bouncing_orbit_guess(p), p.Fr, 1);
  REQUIRE(at_fr.converged);
  const SpecialPoint pd_fr = first_doubling(in_fr, at_fr, 1.5, 1.8);
  const double fr = pd_fr.lambda;  // 1.6535306307 (docs/bifurcation.md)
  CHECK_NEAR(fr, 1.6535306307, 0.0, 1e-9);

  DrumTabletParams q = p;
  q.Fr = fr;
  q.restitution = 0.4;
  const DrumFrozenMap in_e(q, DrumParameter::Restitution);
  CHECK(in_e.parameter_name() == "restitution");
  const PeriodicOrbit at_e = find_periodic_orbit(in_e, bouncing_orbit_guess(q), 0.4, 1);
  REQUIRE(at_e.converged);
  // The map's own difference: rebound flights are exact parabolas, impacts roots to full
  // precision (round-off ~1e-15 / h = 1e-10); truncation h^2 = 1e-10 of an O(1) curvature.
  check_dparam(in_e, at_e.x, 0.4, 1e-5, 1e-8);
  const SpecialPoint pd_e = first_doubling(in_e, at_e, 0.4, 0.6);
  // Both located to 1e-10 in their parameter; dFr/de along the doubling curve is O(1).
  CHECK_NEAR(pd_e.lambda, 0.5, 0.0, 1e-8);
  const Vec dx = angle_difference(in_e, pd_e.x, pd_fr.x);
  CHECK(dx.lpNorm<Eigen::Infinity>() < 1e-7);
}

}  // TEST_SUITE
