// A grazing at which an impact becomes tangent, located from its near-miss side, against a
// bouncing ball written here from scratch (closed-form gap, marched and bisected).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "tests/support/near.hpp"
#include "bifurcation/analysis.hpp"
#include "bifurcation/continuation.hpp"
#include "bifurcation/flat_wall.hpp"
#include "bifurcation/shooting.hpp"

using namespace vibrocoat::bifurcation;

namespace {

constexpr double kE = 0.5;
constexpr double kPi = std::numbers::pi;

/// One return of the bouncing ball from the impact (phi, v) at Gamma: the gap
/// y_ball - Gamma sin(phase) marched in steps of 1e-3 rad to its first sign change, bisected;
/// every local minimum of the marched gap refined by golden section (the closest one returned
/// in `least_gap`). A minimum that touches within the march's resolution is passed (a near miss).
struct Return {
  double phi = 0, v = 0, least_gap = std::numeric_limits<double>::infinity();
};
Return explicit_return(double phi0, double v, double g) {
  const double y0 = g * std::sin(phi0), v0 = g * std::cos(phi0) + v;
  auto gap = [&](double p) {
    const double d = p - phi0;
    return y0 + v0 * d - 0.5 * d * d - g * std::sin(p);
  };
  const double step = 1e-3;
  Return r;
  double a = phi0 + step, ga = gap(a), prev = gap(phi0 + 0.5 * step);
  while (true) {
    const double b = a + step, gb = gap(b);
    if (gb <= 0) {
      double lo = a, hi = b;
      for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
        const double m = 0.5 * (lo + hi);
        (gap(m) > 0 ? lo : hi) = m;
      }
      const double p1 = 0.5 * (lo + hi);
      r.phi = std::fmod(p1, 2 * kPi);
      r.v = kE * -(v0 - (p1 - phi0) - g * std::cos(p1));  // e times the impact speed
      return r;
    }
    if (ga < prev && ga <= gb) {  // a local minimum of the marched gap in (a - step, b)
      double lo = a - step, hi = b;
      const double k = 0.5 * (std::sqrt(5.0) - 1);
      for (int i = 0; i < 120; ++i) {
        const double m1 = hi - k * (hi - lo), m2 = lo + k * (hi - lo);
        (gap(m1) < gap(m2) ? hi : lo) = gap(m1) < gap(m2) ? m2 : m1;
      }
      r.least_gap = std::min(r.least_gap, gap(0.5 * (lo + hi)));
    }
    prev = ga;
    a = b;
    ga = gb;
  }
}

}  // namespace

TEST_CASE("flat wall e = 0.5: the period-3 orbit's tangent landing is located from its near "
          "miss, and the scratch ball's gap minimum at that orbit vanishes there") {
  // Proves: where the period-3 bouncing orbit ends (a landing's speed falls to 0, multiplier
  // ~ 1 / speed), the locator finds the period-2 near-miss orbit beyond it and solves its
  // grazing (converged); the scratch ball (no shared code) closes that orbit and touches the
  // plate at the located Fr.
  const FlatImpactMap map(kE);
  Vec seed(2);
  seed << 4.86060777145, 3.23856124791;  // the period-3 branch at Fr 3.2942 (any nearby guess)
  const PeriodicOrbit start = find_periodic_orbit(map, seed, 3.29421396762, 3);
  REQUIRE(start.converged);
  REQUIRE(start.signature == "B0|B0|B0");
  ContinuationOptions o;
  o.lambda_min = 3.28;
  o.lambda_max = 3.35;
  const Branch b = continue_branch(map, start, o);
  const auto it = std::find_if(b.special.begin(), b.special.end(),
                               [](const SpecialPoint& s) { return s.period_after > 0; });
  REQUIRE(it != b.special.end());
  const SpecialPoint& sp = *it;
  CHECK(sp.type == PointType::Grazing);
  CHECK(sp.converged);
  CHECK(sp.period == 3);
  CHECK(sp.period_after == 2);  // the tangent landing was a section crossing: dropped
  // The near miss is real on the impacting side (its gap minimum grows as Fr falls): the two
  // orbits annihilate at the grazing, a non-smooth fold, which ends the branch.
  CHECK(sp.ends_branch);
  REQUIRE(sp.continues.converged);
  CHECK(sp.continues.lambda < sp.lambda_lo);
  CHECK(sp.lambda_hi - sp.lambda_lo <= 1e-9);
  MESSAGE(fmt::format("grazing at Fr {:.10f}", sp.lambda), " bracket ", sp.lambda_hi - sp.lambda_lo, " orbit "
          "residual ", sp.orbit_residual, " quantity ", sp.boundary_residual);

  // The scratch ball closes the located near-miss orbit: its impacts are bisected to 1e-15
  // rad and its state is the located orbit (orbit residual <= 1e-11), so 1e-9 is loose.
  // sp.x is the near-miss orbit at the bracket's end on its side.
  const bool below = sp.continues.lambda < sp.lambda;
  const double lambda_side = below ? sp.lambda_lo : sp.lambda_hi;
  Return r1 = explicit_return(sp.x[0], sp.x[1], lambda_side);
  Return r2 = explicit_return(r1.phi, r1.v, lambda_side);
  CHECK_NEAR(std::remainder(r2.phi - sp.x[0], 2 * kPi), 0.0, 0.0, 1e-9);
  CHECK_NEAR(r2.v, sp.x[1], 1e-9, 1e-9);

  // At that fixed state the scratch ball's closest near miss, a function of Fr alone, has its
  // zero where the locator put the grazing. Secant on the golden-section minimum (accurate to
  // ~1e-15 in the gap, slope ~1 per unit Fr); the locator's bracket may be 10 locate_tol =
  // 1e-9 wide when converged, and its orbit point belongs to the bracket's end: 1e-9.
  auto least = [&](double fr) {
    const Return a = explicit_return(sp.x[0], sp.x[1], fr);
    const Return c = explicit_return(a.phi, a.v, fr);
    return std::min(a.least_gap, c.least_gap);
  };
  double f0 = lambda_side + (below ? -1e-6 : 1e-6), f1 = lambda_side;
  double g0 = least(f0), g1 = least(f1);
  for (int i = 0; i < 20 && g1 != g0 && std::abs(g1) > 1e-15; ++i) {
    const double f2 = f1 - g1 * (f1 - f0) / (g1 - g0);
    f0 = f1;
    g0 = g1;
    f1 = f2;
    g1 = least(f1);
  }
  MESSAGE(fmt::format("scratch ball's fixed-state zero {:.10f} ({:.2g} from the located Fr)", f1,
                      f1 - sp.lambda));
  CHECK_NEAR(f1, sp.lambda, 0.0, 1e-9);

  // The confirmation recorded in bifurcations.json (the map at fixed state, bisected in Fr)
  // finds the same zero as the scratch ball, to the same 1e-9.
  const SimulatedSides sim = simulate_both_sides(map, sp, AnalysisOptions{});
  CHECK(sim.direct_confirmed);
  CHECK_NEAR(sim.direct_lambda, f1, 0.0, 1e-9);
  // At fixed state one side touches the plate: the near miss on one side only.
  CHECK((sim.direct_below == sp.signature_after) != (sim.direct_above == sp.signature_after));
}
