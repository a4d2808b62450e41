// The flat-wall limit (completely inelastic ball on a plate, Gamma = Fr) against independent
// values: the closed-form thresholds and an explicit phase map written here from scratch.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "tests/support/near.hpp"
#include "bifurcation/continuation.hpp"
#include "bifurcation/flat_wall.hpp"
#include "bifurcation/orbit_diagram.hpp"
#include "bifurcation/shooting.hpp"
#include "tests/bifurcation/test_maps.hpp"

using namespace vibrocoat::bifurcation;
using testing::derivative_pair;
using testing::DerivativePair;
using testing::first_of;

namespace {

constexpr double kPi = std::numbers::pi;
const double kGammaWholePeriod = std::sqrt(1 + kPi * kPi);  // flights first last a period
const double kGammaPd = std::sqrt(4 + kPi * kPi);          // multiplier 1 - sqrt(G^2 - pi^2) = -1

/// An independent explicit lift-off phase map: march the gap y_ball - Gamma sin(phi) in steps of
/// 1e-3 rad from the launch, bisect the first sign change, then relaunch at once if the plate
/// pulls away faster than gravity (1 - Gamma sin(phi1) < 0), else rest until the next
/// phi_L = asin(1 / Gamma) + 2 pi k. Returns the lifted next lift-off phase.
double explicit_next_liftoff(double phi0, double g) {
  const double y0 = g * std::sin(phi0), v0 = g * std::cos(phi0);
  auto gap = [&](double p) {
    const double d = p - phi0;
    return y0 + v0 * d - 0.5 * d * d - g * std::sin(p);
  };
  const double step = 1e-3;
  double a = phi0 + step;
  while (gap(a + step) > 0) a += step;
  double b = a + step;
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    const double m = 0.5 * (a + b);
    (gap(m) > 0 ? a : b) = m;
  }
  const double phi1 = 0.5 * (a + b);
  if (1 - g * std::sin(phi1) < 0) return phi1;
  const double phil = std::asin(1 / g);
  return phil + 2 * kPi * std::ceil((phi1 - phil) / (2 * kPi));
}

/// Its period-1 orbit of one-period flights (P(phi) = phi + 2 pi) by bisection, and the
/// multiplier by a central difference.
double explicit_multiplier(double g) {
  double a = std::asin(1 / g) + 1e-9, b = kPi / 2;
  auto f = [&](double p) { return explicit_next_liftoff(p, g) - p - 2 * kPi; };
  const double fa = f(a);
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) > 0) == (fa > 0) ? a : b) = m;
  }
  const double p = 0.5 * (a + b), h = 1e-5;
  return (explicit_next_liftoff(p + h, g) - explicit_next_liftoff(p - h, g)) / (2 * h);
}


Branch primary_branch(double to) {
  static FlatWallMap map;
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, 0.5), 2.0, 1);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = 1.5;
  o.lambda_max = to;
  return continue_branch(map, start, o);
}

}  // namespace

TEST_SUITE("bifurcation") {

TEST_CASE("flat wall: flights from rest last exactly one period at Gamma = sqrt(1 + pi^2)") {
  const double g = kGammaWholePeriod;
  const FlatFlight f = flat_first_impact(flat_lift_off_phase(g), g);
  CHECK(std::abs(f.duration - 2 * kPi) < 1e-10);
  CHECK(f.near_misses == 0);
  CHECK(flat_first_impact(flat_lift_off_phase(g - 1e-3), g - 1e-3).duration < 2 * kPi);
  CHECK(flat_first_impact(flat_lift_off_phase(g + 1e-3), g + 1e-3).duration > 2 * kPi);
  // The explicit map agrees on the flight below the threshold.
  const double gl = 2.5, phil = std::asin(1 / gl);
  const FlatFlight f2 = flat_first_impact(phil, gl);
  const double phi1 = explicit_next_liftoff(phil + 1e-12, gl);  // sticks: next phi_L
  CHECK(std::abs(phi1 - (phil + 2 * kPi)) < 1e-9);
  CHECK(f2.duration < 2 * kPi);
}

TEST_CASE("flat wall: the lift-off map agrees with the explicit phase map to 1e-9") {
  FlatWallMap map;
  for (double g : {3.4, 3.8, 4.5, 6.0, 7.5}) {
    const double phil = std::asin(1 / g);
    for (double frac : {0.1, 0.4, 0.8}) {
      const double phi0 = phil + frac * (kPi - 2 * phil);
      const double ref = explicit_next_liftoff(phi0, g);
      const double got = map.step(Vec::Constant(1, phi0), g, {}).x[0];
      CAPTURE(g);
      CAPTURE(phi0);
      CHECK(std::abs(wrap_pi(got - ref)) < 1e-9);
    }
  }
}

TEST_CASE("flat wall: analytic multipliers and dP/dGamma agree with central differences") {
  FlatWallMap map;
  int checked = 0;
  for (double g : {3.5, 3.8, 4.4, 5.2, 6.5, 7.9}) {
    const double phil = std::asin(1 / g);
    for (double frac : {0.05, 0.3, 0.6, 0.9}) {
      const double phi0 = phil + frac * (kPi - 2 * phil);
      DerivativePair d;
      if (!derivative_pair(map, phi0, g, d)) continue;
      CAPTURE(g);
      CAPTURE(phi0);
      // Central differences (h = 1e-6) on a map with root-found impacts: truncation h^2 ~ 1e-12,
      // round-off of the roots over h ~ 1e-8; 1e-6 rel + abs leaves margin for large slopes.
      CHECK_NEAR(d.analytic, d.difference, 1e-6, 1e-6);
      const double h = 1e-6;
      const double fdg =
          wrap_pi(map.step(Vec::Constant(1, phi0), g + h, {}).x[0] -
                  map.step(Vec::Constant(1, phi0), g - h, {}).x[0]) / (2 * h);
      CHECK_NEAR(d.dparam, fdg, 1e-6, 1e-6);
      ++checked;
    }
  }
  CHECK(checked > 15);
}

TEST_CASE("flat wall: continuation finds the border collision at sqrt(1 + pi^2) and the period "
          "doubling at sqrt(4 + pi^2), as the explicit phase map does") {
  const Branch br = primary_branch(4.5);
  const SpecialPoint* bc = first_of(br, PointType::BorderCollision);
  REQUIRE(bc != nullptr);
  CHECK(std::abs(bc->lambda - kGammaWholePeriod) < 1e-8);
  CHECK(bc->signature_before == "F0S");
  CHECK(bc->signature_after == "F0R");
  const SpecialPoint* pd = first_of(br, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  CHECK(pd->converged);
  CHECK(std::abs(pd->lambda - kGammaPd) < 1e-8);
  // At the point located to 1e-8 in Gamma the multiplier is -1 to 1e-8 |dmu/dGamma|: 1e-7.
  CHECK_NEAR(pd->multiplier.real(), -1.0, 0.0, 1e-7);
  // The orbit there is the one-period flight phi* = acos(pi / Gamma).
  CHECK(std::abs(wrap_pi(pd->x[0] - std::acos(kPi / pd->lambda))) < 1e-7);
  // The independent explicit map: multiplier -1 between, by bisection in Gamma.
  double a = 3.6, b = 3.85;
  for (int i = 0; i < 40; ++i) {
    const double m = 0.5 * (a + b);
    (explicit_multiplier(m) > -1 ? a : b) = m;
  }
  CHECK(std::abs(0.5 * (a + b) - pd->lambda) < 1e-5);
}

TEST_CASE("flat wall: the period doubling and the end of the period-2 branch from continuation "
          "bracket the period changes of the brute-force orbit diagram") {
  FlatWallMap map;
  const Branch br = primary_branch(4.5);
  const SpecialPoint* pd = first_of(br, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  const PeriodicOrbit two = switch_at_period_doubling(map, *pd, 1e-4);
  REQUIRE(two.converged);
  CHECK(two.lambda > pd->lambda);  // supercritical
  ContinuationOptions o;
  o.lambda_min = 3.0;
  o.lambda_max = 5.0;
  o.direction = 1;
  const Branch br2 = continue_branch(map, two, o, 1);
  // Period 2 of two relaunches turns into stick + relaunch (superstable) at a border collision,
  // and ends where its sticking landing reaches the upper window edge (the map jumps there).
  const SpecialPoint* bc = first_of(br2, PointType::BorderCollision);
  REQUIRE(bc != nullptr);
  CHECK(bc->signature_before == "F0R|F0R");
  CHECK(bc->signature_after == "F0S|F0R");
  double end = 0;
  for (const auto& p : br2.points) {
    end = std::max(end, p.lambda);
    CHECK(p.stable);
  }
  CHECK(end > 4.5);
  OrbitDiagramOptions od;
  od.grid = linear_grid(3.5, 6.0, 126);
  od.x0 = Vec::Constant(1, 0.5);
  od.transient = 3000;
  od.record = 64;
  od.period_tol = 1e-7;
  const auto cols = orbit_diagram([] { return std::make_unique<FlatWallMap>(); }, od);
  const double margin = 0.02;
  for (const auto& c : cols) {
    CAPTURE(c.lambda);
    if (c.lambda < pd->lambda - margin) {
      CHECK(c.period == 1);
    } else if (c.lambda > pd->lambda + margin && c.lambda < end - margin) {
      CHECK(c.period == 2);
      CHECK_NEAR(c.cycles, 2.0, 0.0, 1e-9);  // a sum of impact phases over 2 pi: round-off
    } else if (c.lambda > end + margin) {
      CHECK(c.period == 1);  // the stable orbit of two-period flights (the paper's Fr = 6)
      CHECK_NEAR(c.cycles, 2.0, 0.0, 1e-9);
    }
  }
}

// Proves: the end of the period-2 branch (Fr 4.6033, a landing that becomes tangent) is located
// as a tangency, the squared impact speed solved to 0 inside a bracket below 1e-9, at the Fr
// where the attractor simulated from that orbit stops having period 2 (bisection on direct
// iteration of the map, sharing neither the shooting nor the continuation).
TEST_CASE("flat wall: the period-2 branch ends at a solved tangent landing where simulation "
          "loses period 2") {
  const FlatWallMap map;
  Vec x = Vec::Constant(1, 0.5);
  for (int i = 0; i < 200; ++i) x = map.step(x, 4.3, {}).x;
  PeriodicOrbit start = find_periodic_orbit(map, x, 4.3, 2);
  // Started after the resting return (F0S|F0R) the doubled map jumps there; started from the
  // other point (F0R|F0S) the waiting collapses the jump and the branch goes on through it.
  if (start.signature.rfind("F0S", 0) != 0)
    start = find_periodic_orbit(map, map.step(start.x, 4.3, {}).x, 4.3, 2);
  REQUIRE(start.converged);
  REQUIRE(start.signature == "F0S|F0R");
  const SpecialPoint end =
      testing::solved_branch_end(map, start, 4.0, 5.0, +1, PointType::Grazing, "tangent");
  CHECK(std::abs(end.boundary_residual) < 1e-9);
  CHECK(end.orbit_residual < 1e-10);
  const double simulated = testing::simulated_period_switch(map, end.x, 2, 4.5, 4.7);
  // Both locate the same point: the tangency to its bracket (1e-9), the bisection to 1e-12.
  CHECK_NEAR(end.lambda, simulated, 0.0, 2e-9);
}

// Proves: the bouncing map's analytic Jacobian (implicit function theorem through rebound
// flights, waits at rest and lift-offs) equals central differences of the map, and its
// closed-form period-1 orbit is a fixed point.
TEST_CASE("flat impact map: analytic Jacobian against differences, the closed-form bouncing orbit "
          "is a fixed point") {
  const FlatImpactMap map(0.5);
  int compared = 0;
  for (double gamma : {1.3, 2.2, 3.5}) {
    const Vec orbit = flat_bouncing_orbit(0.5, gamma);
    REQUIRE(orbit.size() == 2);
    const MapStep fixed = map.step(orbit, gamma, {});
    // Exact map, exact orbit: round-off only.
    CHECK(angle_difference(map, fixed.x, orbit).cwiseAbs().maxCoeff() < 1e-12);
    for (double phi : {0.2, 1.0, 2.5, 4.0}) {
      for (double v : {0.0, 0.4, 1.5}) {
        Vec x(2);
        x << phi, v;
        MapRequest jac;
        jac.jacobian = true;
        const MapStep s = map.step(x, gamma, jac);
        for (int j = 0; j < (v == 0 ? 1 : 2); ++j) {
          const double h = 1e-6;
          Vec xp = x, xm = x;
          xp[j] += h;
          xm[j] -= h;
          const MapStep up = map.step(xp, gamma, {}), dn = map.step(xm, gamma, {});
          if (up.signature != s.signature || dn.signature != s.signature) continue;
          const Vec col = angle_difference(map, up.x, dn.x) / (2 * h);
          CAPTURE(gamma);
          CAPTURE(phi);
          CAPTURE(v);
          CAPTURE(s.signature);
          // Central differences of an exact map, h = 1e-6: truncation h^2 ~1e-12 and round-off
          // 1e-16 / h ~1e-10 of the column's scale.
          const double scale = 1 + col.cwiseAbs().maxCoeff();
          for (int r = 0; r < 2; ++r) CHECK_NEAR(s.jacobian(r, j), col[r], 0.0, 1e-7 * scale);
          ++compared;
        }
        const Vec gp = map.step(x, gamma + 1e-6, {}).x, gm = map.step(x, gamma - 1e-6, {}).x;
        if (map.step(x, gamma + 1e-6, {}).signature != s.signature ||
            map.step(x, gamma - 1e-6, {}).signature != s.signature)
          continue;
        const Vec dg = angle_difference(map, gp, gm) / 2e-6;
        for (int r = 0; r < 2; ++r)
          CHECK_NEAR(s.dparam[r], dg[r], 0.0, 1e-7 * (1 + dg.cwiseAbs().maxCoeff()));
      }
    }
  }
  CHECK(compared > 20);
}

}  // TEST_SUITE
