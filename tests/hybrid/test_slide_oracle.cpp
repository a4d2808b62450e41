// An oracle for slides that shares no code with the backends (which both integrate slides with
// CVODE): the slide equation derived here from Newton's law in the rocking drum frame,
//   R psi'' = -g sin(psi + theta) - R theta'' (1 + sin psi) + R theta'^2 cos psi - mu N sgn(psi'),
//   N      = R psi'^2 + g cos(psi + theta) + R theta'' cos psi + R theta'^2 (1 + sin psi)
//            + 2 R theta' psi',
// with theta = (a/R) sin(omega t), integrated by classical RK4 in long double with a fixed small
// step; the slide ends where psi' or N changes sign (linear interpolation between steps).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "tests/support/near.hpp"
#include "hybrid/simulator.hpp"
#include "tests/hybrid/backends.hpp"
#include "tests/hybrid/drum_helpers.hpp"

using namespace vibrocoat;
using namespace vibrocoat::test;
using hybrid::models::kSlide;
using hybrid::models::run_tablet;

namespace {

using LD = long double;

struct SlideEnd {
  LD t = 0, psi = 0;
  std::string how;  // "stop" (psi' = 0) or "liftoff" (N = 0)
};

/// Slides from rest at psi0, t = 0, in the direction of the unbalanced tangential force.
SlideEnd oracle_slide(const hybrid::models::DrumTabletParams& p, LD psi0, LD h) {
  const LD R = p.R, g = p.g, mu = p.mu, eps = p.a_over_R;
  const LD w = std::sqrt(static_cast<LD>(p.Fr) * g / (eps * R));
  auto th = [&](LD t) { return eps * std::sin(w * t); };
  auto th1 = [&](LD t) { return eps * w * std::cos(w * t); };
  auto th2 = [&](LD t) { return -eps * w * w * std::sin(w * t); };
  auto normal = [&](LD t, LD psi, LD dpsi) {
    return R * dpsi * dpsi + g * std::cos(psi + th(t)) + R * th2(t) * std::cos(psi) +
           R * th1(t) * th1(t) * (1 + std::sin(psi)) + 2 * R * th1(t) * dpsi;
  };
  auto drive = [&](LD t, LD psi) {  // tangential force per unit mass without friction
    return -g * std::sin(psi + th(t)) - R * th2(t) * (1 + std::sin(psi)) +
           R * th1(t) * th1(t) * std::cos(psi);
  };
  const LD dir = drive(0, psi0) > 0 ? 1 : -1;  // the sense of the slip at t = 0
  auto acc = [&](LD t, LD psi, LD dpsi) {
    return (drive(t, psi) - dir * mu * normal(t, psi, dpsi)) / R;
  };
  LD t = 0, x = psi0, v = 0;
  for (long k = 0; k < 100000000L; ++k) {
    const LD a1 = acc(t, x, v), x1 = v;
    const LD a2 = acc(t + h / 2, x + h / 2 * x1, v + h / 2 * a1), x2 = v + h / 2 * a1;
    const LD a3 = acc(t + h / 2, x + h / 2 * x2, v + h / 2 * a2), x3 = v + h / 2 * a2;
    const LD a4 = acc(t + h, x + h * x3, v + h * a3), x4 = v + h * a3;
    const LD xn = x + h / 6 * (x1 + 2 * x2 + 2 * x3 + x4), vn = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    const LD n0 = normal(t, x, v), n1 = normal(t + h, xn, vn);
    // After the first step the slide velocity has the sense dir; it ends at psi' = 0 or N = 0.
    if (k > 0 && (dir * vn <= 0 || n1 <= 0)) {
      const bool stop = dir * vn <= 0 && (n1 > 0 || dir * v / (dir * v - dir * vn) < n0 / (n0 - n1));
      const LD s = stop ? v / (v - vn) : n0 / (n0 - n1);
      return {t + s * h, x + s * (xn - x), stop ? "stop" : "liftoff"};
    }
    t += h;
    x = xn;
    v = vn;
  }
  FAIL("the oracle slide did not end");
  return {};
}

}  // namespace

TEST_SUITE("hybrid.slide_oracle") {
  TEST_CASE_TEMPLATE("a slide from rest high on the wall ends (stop or lift-off) where a long-double "
                     "RK4 integration of the independently derived slide equation ends it",
                     B, TightCvode, Analytic) {
    for (double psi0 : {1.5, 1.2}) {
      for (double mu : {0.3, 0.6}) {
        CAPTURE(psi0);
        CAPTURE(mu);
        const auto prm = drum(0.03, 3.0, mu);
        const hybrid::models::DrumTablet model(prm);
        B backend;
        const auto run = run_tablet(model, backend, psi0, 0.2);
        const auto& ev = run.trajectory.events;
        // The slide that starts at t = 0 and the event that ends it.
        size_t k = 0;
        while (k < ev.size() && ev[k].mode_after != kSlide) ++k;
        if (k + 1 >= ev.size()) continue;  // rest holds at this psi0, mu: no slide to check
        REQUIRE(ev[k].t.seconds(model.period()) == 0.0);
        const auto& end = ev[k + 1];
        const double T = model.period();
        // h = 2e-7 s: RK4's global error ~ (h / t_slide)^4 is far below 1e-12; the linear
        // interpolation of the crossing errs by ~ h^2 |f''| / |f'| < 1e-11 s.
        const SlideEnd o = oracle_slide(prm, psi0, 2e-7L);
        CAPTURE(end.name);
        CAPTURE(o.how);
        // psi' = 0 is logged "stop" (rest holds) or "reverse" (it slides back): both end it.
        if (o.how == "stop") CHECK((end.name == "stop" || end.name == "reverse"));
        else CHECK(end.name == "liftoff");
        // The backends locate events to ~1e-12 s relative (rtol 1e-12): 1e-9 s and 1e-9 rad
        // leave room for the oracle's interpolation.
        CHECK_NEAR(end.t.seconds(T), static_cast<double>(o.t), 0.0, 1e-9);
        const double psi = model.position(end.mode_before, end.t.tau, end.x_before, end.p_before).psi;
        CHECK_NEAR(psi, static_cast<double>(o.psi), 0.0, 1e-9);
      }
    }
  }
}
