// The `coulomb` impact rule's stick/slip surface |v_t| = mu P on the drum's frozen-position map
// (docs/bifurcation.md "Impact friction"): the map's Jacobian on both sides of it, the border
// collision of the period-1 orbit located against an independent root, and the landing's switch
// seen in direct simulation on either side.
#include <doctest/doctest.h>

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "bifurcation/continuation.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/pd_boundary.hpp"
#include "bifurcation/shooting.hpp"
#include "hybrid/analytic_backend.hpp"
#include "hybrid/simulator.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::bifurcation;
namespace hybrid = vibrocoat::hybrid;
namespace models = vibrocoat::hybrid::models;
using models::DrumTablet;
using models::DrumTabletParams;

namespace {

constexpr double kMu = 0.17;  // a/R 0.03, psi* = 0, e = 0: the period-1 orbit `IR` meets the
                              // surface near Fr 3.9603 (sticks above, slips through below)
constexpr const char* kSurface = "impact where |v_t| = mu P";

DrumTabletParams coulomb(double mu) {
  DrumTabletParams p;  // a/R 0.03, R 0.1, e = 0, impact_friction coulomb (the default)
  p.mu = mu;
  return p;
}

/// The slip margin |v_t| - mu P of the return from x (units a omega): the map's own decision
/// (`surface`: floor's |v_t| (1 - k) - mu P).
double slip_margin(const MapStep& s, const char* surface = kSurface) {
  for (const auto& d : s.decisions)
    if (d.event.find(surface) != std::string::npos) return d.value;
  FAIL("no stick/slip decision in the return");
  return 0;
}

/// The first landing of one return simulated directly (hybrid::Simulator, no map code): the
/// tablet placed at psi* = 0 at phase phi with dpsi/dt = u (at rest if u = 0 and the wall
/// pushes), run to its first impact (placed on the wall, it lifts off first). Returns |v_t| - mu P of that impact
/// (m/s) and in `w_after` the relative tangential velocity just after its reset (m/s).
double simulated_landing(const DrumTabletParams& p, double phi, double u, double* w_after) {
  const DrumTablet model(p);
  hybrid::AnalyticBackend backend;
  hybrid::SimulatorOptions so;
  so.keep_states = true;
  hybrid::Simulator sim(model, backend, so);
  const double omega = model.kinematics().omega();
  const bool rest = u == 0 && model.kinematics().normal_rest(phi / omega, 0.0) >= 0;
  hybrid::Vec x(2), ps(2);
  x << 0.0, u;
  ps << (u < 0 ? -1.0 : 1.0), 0.0;
  const hybrid::StopPredicate stop = [](const hybrid::EventRecord& e) {
    return models::is_event(e.kind, models::DrumEvent::Impact);
  };
  const auto tr = sim.run(rest ? models::kRest : models::kSlide, rest ? hybrid::Vec() : x,
                          rest ? DrumTablet::rest_constants(0.0) : ps,
                          hybrid::TimePoint{0, phi / omega}, hybrid::TimePoint{20, 0.0}, stop);
  std::size_t i = 0;
  for (; i < tr.events.size(); ++i)
    if (models::is_event(tr.events[i].kind, models::DrumEvent::Impact)) break;
  REQUIRE(i < tr.events.size());
  const hybrid::EventRecord& imp = tr.events[i];
  std::size_t j = i;
  while (j + 1 < tr.events.size() && tr.events[j + 1].continues) ++j;
  const hybrid::EventRecord& out = tr.events[j];
  const double tau = imp.t.tau;
  const auto pos = model.position(out.mode_after, tau, out.x_after, out.p_after);
  const auto v = model.relative_velocity(out.mode_after, tau, out.x_after, out.p_after);
  *w_after = v.x * std::cos(pos.psi) + v.y * std::sin(pos.psi);
  return model.impact_slip_margin(tau, imp.x_before, imp.p_before);
}

/// The period-1 attractor of the coulomb map at Fr (1000 returns from the diagram's start).
PeriodicOrbit attractor(const DrumFrozenMap& map, double fr) {
  Vec x0(2);
  x0 << 0.5, 0.0;
  const PeriodicOrbit o = settle_on_orbit(map, x0, fr, 1000);
  REQUIRE(o.converged);
  return o;
}

/// The frozen map's return from its period-1 attractor at fr with the Jacobian, checked: the
/// return has signature `signature` and lands at least 1e-4 a omega from `surface`, and each
/// Jacobian column equals the central difference of the map (step 1e-5, both stencil points of
/// that signature and on the same side of the surface) within tol times the column's scale
/// 1 + max |column|.
MapStep check_jacobian_at_attractor(const DrumFrozenMap& map, double fr, const char* signature,
                                    const char* surface, double tol) {
  MapRequest jac;
  jac.jacobian = true;
  const PeriodicOrbit o = attractor(map, fr);
  MapStep s = map.step(o.x, fr, jac);
  CHECK(s.signature == signature);
  const double margin = slip_margin(s, surface);
  MESSAGE(fmt::format("Fr {}: margin {:.3e} a omega", fr, margin));
  CHECK(std::abs(margin) > 1e-4);
  for (int j = 0; j < 2; ++j) {
    const double h = 1e-5;
    Vec xp = o.x, xm = o.x;
    xp[j] += h;
    xm[j] -= h;
    const MapStep up = map.step(xp, fr, {}), dn = map.step(xm, fr, {});
    REQUIRE(up.signature == s.signature);
    REQUIRE(dn.signature == s.signature);
    REQUIRE(slip_margin(up, surface) * margin > 0);
    REQUIRE(slip_margin(dn, surface) * margin > 0);
    const Vec column = angle_difference(map, up.x, dn.x) / (2 * h);
    const double scale = 1 + column.cwiseAbs().maxCoeff();
    CAPTURE(j);
    for (int i = 0; i < 2; ++i) CHECK_NEAR(s.jacobian(i, j), column[i], 0.0, tol * scale);
  }
  return s;
}

/// The border collision with `surface` found by the continuation of the period-1 attractor over
/// Fr in [from, to], checked: located (converged), gone through (it does not end the branch, the
/// orbit has signature `signature` on both sides), and the branch ends only by leaving the range.
SpecialPoint located_border(const DrumFrozenMap& map, double from, double to, const char* surface,
                            const char* signature) {
  ContinuationOptions o;
  o.lambda_min = from;
  o.lambda_max = to;
  const Branch br = continue_branch(map, attractor(map, from), o);
  const SpecialPoint* border = nullptr;
  for (const auto& sp : br.special)
    if (sp.type == PointType::BorderCollision && sp.event.find(surface) != std::string::npos)
      border = &sp;
  REQUIRE(border != nullptr);
  CHECK(border->converged);
  CHECK_FALSE(border->ends_branch);
  CHECK(border->signature_before == signature);
  CHECK(border->signature_after == signature);
  CHECK(br.end_reason == "left the parameter range");
  return *border;
}

/// |v_t| / P at the landing of the mu = inf `stick` rule's period-1 orbit at Fr: the friction
/// a coulomb landing of that orbit needs to stick. The stick rule's map (1-D, lift-off phase)
/// solves the orbit; the landing comes from a direct simulation of one return.
double stick_orbit_friction_ratio(double fr, double* phase) {
  DrumTabletParams p;  // mu = inf, stick
  p.Fr = fr;
  const DrumFrozenMap stick(p, DrumParameter::Fr);
  const PeriodicOrbit o = find_periodic_orbit(stick, Vec::Constant(1, *phase), fr, 1);
  REQUIRE(o.converged);
  *phase = o.x[0];
  const DrumTablet model(p);
  hybrid::AnalyticBackend backend;
  hybrid::SimulatorOptions so;
  so.keep_states = true;
  hybrid::Simulator sim(model, backend, so);
  const hybrid::StopPredicate stop = [](const hybrid::EventRecord& e) {
    return models::is_event(e.kind, models::DrumEvent::Impact);
  };
  const double omega = model.kinematics().omega();
  // Placed at rest at psi* at its lift-off phase: N_rest = 0 there, it leaves at once.
  const auto tr = sim.run(models::kRest, hybrid::Vec(), DrumTablet::rest_constants(0.0),
                          hybrid::TimePoint{0, o.x[0] / omega}, hybrid::TimePoint{20, 0.0}, stop);
  for (const auto& e : tr.events)
    if (models::is_event(e.kind, models::DrumEvent::Impact)) {
      const models::ImpactState hit = model.impact_state(e.t.tau, e.x_before, e.p_before);
      return std::abs(hit.v_t) / hit.P;
    }
  FAIL("no landing");
  return 0;
}

}  // namespace

TEST_SUITE("bifurcation") {

// Proves: on both sides of the coulomb surface |v_t| = mu P (the period-1 orbit's landing
// slipping through at Fr 3.95, sticking at 3.97), the frozen map's saltation-chain Jacobian
// (flight flows, the impact guard, the coulomb reset's Jacobian on the state's side, the
// relaunch) equals central differences of the simulated map, and its dpsi/dt row jumps from
// O(1) (slip: the landing's v_t carries through) to 0 (stick: every lift-off from rest).
TEST_CASE("drum map, coulomb: the Jacobian equals differences of the map on both sides of "
          "|v_t| = mu P, and its dpsi/dt row jumps from O(1) to 0 across") {
  const DrumFrozenMap map(coulomb(kMu), DrumParameter::Fr);
  Mat row1[2];
  for (int side = 0; side < 2; ++side) {
    const double fr = side == 0 ? 3.95 : 3.97;  // slips through : sticks
    CAPTURE(fr);
    // A return without slides is exact parabolas and event roots to full precision, so the
    // difference's round-off is ~2e-15 / h (measured: 2e-8 at h = 1e-7) and its truncation
    // h^2 |P'''| / 6 ~ 5e-11 at h = 1e-5 (D(1e-4) - D(1e-5) = 5e-9); the impact reset's own
    // fourth-order difference (relative step 2e-4) errs ~1e-9. Tolerance 1e-8 of each column's
    // scale: 8 times that sum, and far below a wrong or missing saltation term (the jump between
    // the sides is O(1)). The step moves the margin by ~1e-5, well inside |margin| >= 1e-4: both
    // stencil points keep the side.
    const MapStep s = check_jacobian_at_attractor(map, fr, "IR", kSurface, 1e-8);
    CHECK(slip_margin(s) * (side == 0 ? 1 : -1) > 1e-4);  // 1.7e-3 / -5.4e-4 a omega
    row1[side] = s.jacobian.row(1);
  }
  // The kink: dpsi/dt after the lift-off follows (phi, u) when slipping, and is 0 when sticking.
  CHECK(row1[0].cwiseAbs().maxCoeff() > 0.1);
  CHECK(row1[1].cwiseAbs().maxCoeff() < 1e-8);
}

// Proves: the continuation locates the period-1 orbit's stick/slip border collision at mu 0.17
// (a continuous border collision it goes through, named by the slip margin) at the Fr where the
// mu = inf stick rule's orbit lands with |v_t| = 0.17 P: an independent root in Fr (bisection
// on a directly simulated landing of the 1-D stick map's orbit, sharing no continuation or
// decision code). On the sticking side the coulomb orbit is the stick orbit (zero relative
// velocity after the impact either way), so the two must meet there.
TEST_CASE("the coulomb period-1 orbit's stick/slip border at mu 0.17 is where the stick rule's "
          "orbit lands with |v_t| = 0.17 P") {
  double phase = 0.54, lo = 3.9, hi = 4.05;
  REQUIRE(stick_orbit_friction_ratio(lo, &phase) > kMu);  // needs more friction: slips
  REQUIRE(stick_orbit_friction_ratio(hi, &phase) < kMu);  // sticks
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (stick_orbit_friction_ratio(mid, &phase) > kMu ? lo : hi) = mid;
  }
  const double root = 0.5 * (lo + hi);
  MESSAGE(fmt::format("stick orbit: |v_t| / P = 0.17 at Fr {:.12f}", root));

  const DrumFrozenMap map(coulomb(kMu), DrumParameter::Fr);
  const SpecialPoint border = located_border(map, 3.9, 4.05, kSurface, "IR");
  // The bracket is 1e-10 (locate_tol); the root's 1e-12 plus the orbits' 1e-12 through a ratio
  // whose slope is ~0.03 per unit Fr: 1e-9 holds both.
  CHECK_NEAR(border.lambda, root, 0.0, 1e-9);
  MESSAGE(fmt::format("located {:.12f}, bracket {:.1e}", border.lambda,
                      border.lambda_hi - border.lambda_lo));
}

// Proves: the located border is the landing's switch in direct simulation: 1e-3 below it the
// attractor's landing slips through the impact (|v_t| > mu P, v_t kept minus mu P, the next
// lift-off at dpsi/dt != 0), 1e-3 above it sticks (|v_t| <= mu P, zero tangential velocity
// after the impact, every lift-off from relative rest), both seen in a hybrid::Simulator run
// from the attractor's state that shares no code with the map.
TEST_CASE("either side of the located stick/slip border, direct simulation shows the landing "
          "slip through (below) and stick (above)") {
  const DrumFrozenMap map(coulomb(kMu), DrumParameter::Fr);
  ContinuationOptions o;
  o.lambda_min = 3.9;
  o.lambda_max = 4.0;
  const Branch br = continue_branch(map, attractor(map, 3.9), o);
  double fr_b = 0;
  for (const auto& sp : br.special)
    if (sp.event.find(kSurface) != std::string::npos) fr_b = sp.lambda;
  REQUIRE(fr_b > 3.9);
  for (int side = 0; side < 2; ++side) {
    const double fr = fr_b + (side == 0 ? -1e-3 : 1e-3);
    CAPTURE(fr);
    const PeriodicOrbit at = attractor(map, fr);
    DrumTabletParams p = coulomb(kMu);
    p.Fr = fr;
    double w_after = 0;
    const double margin = simulated_landing(p, at.x[0], at.x[1], &w_after);
    if (side == 0) {
      CHECK(margin > 0);
      // v_t - sign(v_t) mu P: its size is the margin (the two are formed apart, to 1e-15 m/s).
      CHECK_NEAR(std::abs(w_after), margin, 0.0, 1e-14);
      CHECK(std::abs(at.x[1]) > 1e-6);
    } else {
      CHECK(margin < 0);
      CHECK(w_after == 0.0);
      CHECK(at.x[1] == 0.0);
    }
  }
}

// Proves: on both sides of floor's border |v_t| (1 - k) = mu P (k 0.66, mu 0.1: the primary
// period-1 orbit `IL` crosses it near Fr 2.6806), the frozen map's saltation-chain Jacobian
// (with floor's reset Jacobian on the state's side) equals central differences of the simulated
// map, and differs across it (the landing keeps k v_t on one side, v_t - mu P on the other); the
// continuation locates the crossing as a continuous border collision it goes through, where a
// directly simulated landing from the located orbit point has zero margin.
TEST_CASE("drum map, floor: the Jacobian equals differences of the map on both sides of "
          "|v_t| (1 - k) = mu P, and the located border is where a simulated landing meets it") {
  constexpr const char* kFloorSurface = "impact where |v_t| (1 - k) = mu P";
  DrumTabletParams p = coulomb(0.1);
  p.impact_friction = models::ImpactFriction::Floor;
  p.impact_tangential_floor = 0.66;
  const DrumFrozenMap map(p, DrumParameter::Fr);
  Mat J[2];
  for (int side = 0; side < 2; ++side) {
    const double fr = side == 0 ? 2.66 : 2.70;
    CAPTURE(fr);
    // The return has a slide (CVODE, rtol 1e-12 in the map): its error in the map ~1e-11, so
    // the difference's round-off ~1e-11 / h = 1e-6 at h = 1e-5, and truncation ~5e-11;
    // tolerance 1e-5 of the column's scale, far below the O(0.1) jump across the border.
    J[side] = check_jacobian_at_attractor(map, fr, "IL", kFloorSurface, 1e-5).jacobian;
  }
  CHECK((J[0] - J[1]).cwiseAbs().maxCoeff() > 0.05);

  const SpecialPoint border = located_border(map, 2.6, 2.75, kFloorSurface, "IL");
  p.Fr = border.lambda;
  double w_after = 0;
  const double margin = simulated_landing(p, border.x[0], border.x[1], &w_after);
  MESSAGE(fmt::format("located Fr {:.10f}; simulated landing there: margin {:.2e} m/s, v_t' {:.4f} m/s",
                      border.lambda, margin, w_after));
  // The bracket 1e-10 in Fr moves the margin by ~1e-10 m/s (its slope is O(1) per unit Fr).
  CHECK_NEAR(margin, 0.0, 0.0, 1e-8);
}

// Proves: (1) the two-parameter period-doubling curve solved at mu 0.166 (where Newton on the
// augmented system stalls just above 1e-11, at the map's noise floor, as the continuation's own
// corrector does) gives the one-parameter location from Fr 2; (2) the curve's end near mu 0.16724
// is located as the stick/slip border collision |v_t| = mu P on its margin, at the (mu, Fr) where
// the mu = inf stick rule's orbit lands with |v_t| / P = mu: there the slipping orbit is the
// sticking one (the reset is continuous), an independent root sharing no continuation code.
TEST_CASE("the coulomb PD curve in (mu, Fr) solves at mu 0.166 like the one-parameter location, "
          "and ends on the stick/slip border located on its margin") {
  const MapFamily family = [](double mu) {
    return std::unique_ptr<PoincareMap>(new DrumFrozenMap(coulomb(mu), DrumParameter::Fr));
  };
  const std::vector<double> at = {0.166};
  ContinuationOptions co;
  co.lambda_min = 1.05;
  co.lambda_max = 20;
  const auto one = period_doubling_boundary(family, at, Vec::Constant(2, 0.0), 2.0, 50, co, 1);
  REQUIRE(one[0].found);
  auto map = family(0.166);
  const Branch br = continue_branch(*map, settle_on_orbit(*map, Vec::Constant(2, 0.0), 2.0, 50), co);
  const SpecialPoint* pd = nullptr;
  for (const auto& sp : br.special)
    if (sp.type == PointType::PeriodDoubling) { pd = &sp; break; }
  REQUIRE(pd != nullptr);
  ContinuationOptions c2;
  c2.param_scale = 0.1;
  const auto curve = continue_period_doubling(family, *pd, 0.166, 0.165, 0.1675, c2, at);
  REQUIRE(curve.at.size() == 1);
  REQUIRE(curve.at[0].converged);
  // Both solve the same orbit to the noise floor 1e-8 (its Fr through the multiplier's slope).
  CHECK_NEAR(curve.at[0].lambda, one[0].lambda, 0.0, 1e-8);
  const BoundaryPoint* end = nullptr;
  for (const auto& b : curve.curve)
    if (!b.found && b.type == PointType::BorderCollision &&
        b.note.find("impact where |v_t| = mu P") != std::string::npos)
      end = &b;
  REQUIRE(end != nullptr);
  CHECK(end->note.find(": located") != std::string::npos);
  double phase = 0.54;
  const double ratio = stick_orbit_friction_ratio(end->lambda, &phase);
  MESSAGE(end->note);
  MESSAGE(fmt::format("curve end mu {:.10f} Fr {:.10f}; stick orbit |v_t| / P there {:.10f}",
                      end->second, end->lambda, ratio));
  // Located to 1e-10 in mu; the end's Fr carries the curve's noise-floor error (~1e-8), which
  // moves |v_t| / P by its slope (~0.03 per unit Fr): 1e-8 holds both.
  CHECK_NEAR(end->second, ratio, 0.0, 1e-8);
}

}  // TEST_SUITE
