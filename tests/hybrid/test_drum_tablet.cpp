#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tests/support/near.hpp"
#include "tests/hybrid/backends.hpp"
#include "tests/hybrid/drum_helpers.hpp"

using namespace vibrocoat;
using namespace vibrocoat::test;
using hybrid::models::kFlight;
using hybrid::models::kRest;
using hybrid::models::run_tablet;

namespace {

constexpr double kPi = std::numbers::pi;

struct Shot {
  double t_liftoff, t_impact;
  hybrid::Vec launch_state, launch_p, impact_state;
};

// The first flight of a tablet started at rest at the bottom.
template <class B>
Shot first_flight(const DrumTabletParams& prm) {
  const DrumTablet model(prm);
  B backend;
  const auto run = run_tablet(model, backend, 0.0, 3 * model.period());
  const auto lo = events_named(run.trajectory, "liftoff");
  const auto im = events_named(run.trajectory, "impact");
  REQUIRE(!lo.empty());
  REQUIRE(!im.empty());
  return {lo[0]->t.seconds(model.period()), im[0]->t.seconds(model.period()), lo[0]->x_after,
          lo[0]->p_after, im[0]->x_before};
}

}  // namespace

TEST_SUITE("hybrid.drum_tablet") {
  TEST_CASE_TEMPLATE("lift-off time equals the exact root of N(t) = 0 to 1e-10 s", B,
                     TightCvode, Analytic) {
    for (double Fr : {1.5, 3.0, 5.0}) {
      const auto prm = drum(0.03, Fr);
      const DrumTablet model(prm);
      const double w = model.kinematics().omega();
      // N falls through zero in (0, pi/2]: bracket from the start at s = 0 to the minimum.
      const long double s_root =
          bisect([&](long double s) { return normal_bottom_over_g(prm, s); }, 0.0L, kPi / 2);
      const Shot shot = first_flight<B>(prm);
      CHECK(std::fabs(shot.t_liftoff - static_cast<double>(s_root / w)) < 1e-10);
    }
  }

  TEST_CASE("Eq. 29 (sin(omega t) = 1/Fr) is early by less than 0.1 rad of phase, the curvature term delays lift-off") {
    for (double Fr : {1.5, 2.0, 3.0, 5.0}) {
      const auto prm = drum(0.05, Fr);
      const DrumTablet model(prm);
      const Shot shot = first_flight<TightCvode>(prm);
      const double phase = model.kinematics().omega() * shot.t_liftoff;
      const double eq29 = std::asin(1.0 / Fr);
      CHECK(phase > eq29);
      CHECK(phase - eq29 < 0.1);
    }
  }

  TEST_CASE("take-off speed equals Eq. 30, 2 a omega cos(omega t) cos(theta0), to 1e-12") {
    const auto prm = drum(0.03, 3.0);
    const DrumTablet model(prm);
    const Shot shot = first_flight<TightCvode>(prm);
    const double a = prm.a_over_R * prm.R, w = model.kinematics().omega();
    const double theta0 = kPi / 4;  // the article's angle at the pivot, psi = 0
    const double eq30 = 2 * a * w * std::cos(w * shot.t_liftoff) * std::cos(theta0);
    const auto v = model.flight_velocity(shot.launch_state.data());
    const double speed = std::hypot(v.x, v.y);
    // Eq. 30 evaluated at the located lift-off: the same closed form, round-off only.
    CHECK_NEAR(speed, eq30, 0.0, 1e-12);
  }

  TEST_CASE_TEMPLATE("impact time equals the parabola-circle intersection to 1e-10 s", B,
                     TightCvode, Analytic) {
    for (double Fr : {2.0, 3.0, 5.0, 8.0}) {
      const auto prm = drum(0.03, Fr);
      const DrumTablet model(prm);
      const auto& kin = model.kinematics();
      const Shot shot = first_flight<B>(prm);
      // Independent: launch point and velocity, free parabola, the circle |x - C(t)| = R.
      const long double tl = shot.t_liftoff, psi = shot.launch_p[1], th = shot.launch_p[2];
      const long double R = prm.R, g = prm.g, eps = prm.a_over_R, w = kin.omega();
      const long double X = R + R * std::sin(psi), Y = -R * std::cos(psi);
      const long double x0 = std::cos(th) * X - std::sin(th) * Y, y0 = std::sin(th) * X + std::cos(th) * Y;
      const auto v0 = model.flight_velocity(shot.launch_state.data());
      const long double vx = v0.x, vy = v0.y;
      auto outside = [&](long double t) {
        const long double tau = t - tl, thc = eps * std::sin(w * t);
        const long double dx = x0 + vx * tau - R * std::cos(thc);
        const long double dy = y0 + vy * tau - 0.5L * g * tau * tau - R * std::sin(thc);
        return std::sqrt(dx * dx + dy * dy) - R;  // > 0 outside the drum
      };
      // Bracket: inside a little after lift-off, outside at the detected impact + a margin.
      long double a = tl + 1e-4L / w, b = shot.t_impact + 1e-6;
      REQUIRE(outside(b) > 0);
      REQUIRE(outside(a) < 0);
      const long double t_ref = bisect([&](long double t) { return -outside(t); }, a, b);
      CHECK(std::fabs(shot.t_impact - static_cast<double>(t_ref)) < 1e-10);
    }
  }

  TEST_CASE("in flight the inertial velocity changes by gravity alone") {
    const auto prm = drum(0.03, 3.0);
    const DrumTablet model(prm);
    const Shot shot = first_flight<TightCvode>(prm);
    const double dt = shot.t_impact - shot.t_liftoff;
    const auto v0 = model.flight_velocity(shot.launch_state.data());
    const auto v1 = model.flight_velocity(shot.impact_state.data());
    // Ballistic flight is integrated in closed form: round-off only (|v| ~ 0.1 m/s).
    CHECK_NEAR(v1.x, v0.x, 0.0, 1e-13);
    CHECK(std::fabs(v1.y - (v0.y - prm.g * dt)) < 1e-11);
  }

  TEST_CASE("at rest the tablet moves with the wall: on the rotating circle, fixed in the drum frame") {
    const auto prm = drum(0.03, 0.8);  // never lifts off
    const DrumTablet model(prm);
    TightCvode backend;
    hybrid::SimulatorOptions o;
    o.sample_dt = model.period() / 50;
    const auto run = run_tablet(model, backend, 0.3, 2 * model.period(), o);
    REQUIRE(run.trajectory.samples.size() > 90);
    for (const auto& s : run.trajectory.samples) {
      const auto& seg = run.trajectory.segments[s.segment];
      REQUIRE(seg.mode == kRest);
      const auto pos = model.position(seg.mode, s.t.tau, s.x, seg.p);
      const auto c = model.kinematics().centre(s.t.tau);
      // Rest is a closed-form position on the wall: round-off of R ~ 0.1 m and psi ~ 0.3 rad.
      CHECK_NEAR(std::hypot(pos.inertial.x - c.x, pos.inertial.y - c.y), prm.R, 1e-14, 0.0);
      CHECK_NEAR(pos.psi, 0.3, 1e-14, 0.0);
    }
    CHECK(run.omega_circ == 0.0);
  }

  TEST_CASE("moderate_angle_sincos is within 2 ulps of the long-double sin and cos (|x| <= 1e3, "
            "and near 1e5 where the reduction is largest)") {
    // The reference is the x87 long-double libm, a second implementation; 2 ulps bound the
    // polynomials' rounding (1.5 ulps measured over 2e6 points).
    auto ulps = [](double got, long double ref) {
      const double r = static_cast<double>(ref);
      const double ulp = std::nextafter(std::fabs(r), INFINITY) - std::fabs(r);
      return static_cast<double>(std::fabs(got - ref)) / ulp;
    };
    double worst = 0;
    for (int k = -20000; k <= 20000; ++k) {
      for (const double x : {k * 0.05 + 1e-3 * std::sin(k), 1e5 - k * 1e-3, k * 1e-7}) {
        const hybrid::models::SinCos v = hybrid::models::moderate_angle_sincos(x);
        worst = std::max({worst, ulps(v.sin, sinl(x)), ulps(v.cos, cosl(x))});
      }
    }
    CHECK(worst <= 2.0);
  }

  TEST_CASE("cvode (Adams and BDF) and the analytic backend agree on the final psi to 1e-8 rad") {
    for (double Fr : {2.0, 3.0, 5.0}) {
      const DrumTablet model(drum(0.03, Fr));
      TightCvode a;
      TightCvodeBdf b;
      Analytic c;
      const double pa = run_tablet(model, a, 0.0, 0.5).psi_end;
      const double pb = run_tablet(model, b, 0.0, 0.5).psi_end;
      const double pc = run_tablet(model, c, 0.0, 0.5).psi_end;
      CHECK(std::fabs(pa - pc) < 1e-8);
      CHECK(std::fabs(pb - pc) < 1e-8);
    }
  }

  TEST_CASE("finite friction: cvode and analytic agree, and events strictly alternate in time") {
    const DrumTablet model(drum(0.02, 2.0, 0.4));
    TightCvode a;
    Analytic c;
    const auto ra = run_tablet(model, a, 0.0, 0.5);
    const auto rc = run_tablet(model, c, 0.0, 0.5);
    CHECK(std::fabs(ra.psi_end - rc.psi_end) < 1e-8);
    REQUIRE(ra.trajectory.events.size() == rc.trajectory.events.size());
    for (size_t i = 0; i < ra.trajectory.events.size(); ++i)
      CHECK(ra.trajectory.events[i].name == rc.trajectory.events[i].name);
    const double T = model.period();
    // One reset may log two events at one instant: an impact whose friction stops the tablet
    // where static friction cannot hold it is followed by a slip (or, where N < 0, a relaunch).
    for (size_t i = 1; i < ra.trajectory.events.size(); ++i) {
      const auto& e = ra.trajectory.events[i];
      if (e.continues) CHECK(e.t.seconds(T) == ra.trajectory.events[i - 1].t.seconds(T));
      else CHECK(e.t.seconds(T) > ra.trajectory.events[i - 1].t.seconds(T));
    }
  }

  TEST_CASE("every recorded event's kind names it: start/end kinds at the ends, the model's events between") {
    for (double e : {0.0, 0.5}) {
      auto prm = drum(0.03, 3.0, 0.4);
      prm.restitution = e;
      const DrumTablet model(prm);
      Analytic c;
      const auto& ev = run_tablet(model, c, 0.0, 0.5).trajectory.events;
      REQUIRE(ev.size() > 4);
      CHECK(ev.front().kind == hybrid::kStartEvent);
      CHECK(ev.back().kind == hybrid::kEndEvent);
      for (size_t i = 1; i + 1 < ev.size(); ++i)
        CHECK(ev[i].name == hybrid::models::drum_event_name(static_cast<hybrid::models::DrumEvent>(ev[i].kind)));
    }
  }
}

TEST_SUITE("hybrid.drum_tablet.mu_inf_rules") {
  TEST_CASE("stick and limit agree event for event until the first immediate relaunch") {
    auto prm = drum(0.03, 4.0);
    const DrumTablet stick(prm);
    prm.mu_inf_impact = hybrid::models::MuInfImpact::Limit;
    const DrumTablet limit(prm);
    TightCvode a, b;
    const auto rs = run_tablet(stick, a, 0.0, 0.5).trajectory.events;
    const auto rl = run_tablet(limit, b, 0.0, 0.5).trajectory.events;
    size_t first_relaunch = rs.size();
    for (size_t i = 0; i < rs.size(); ++i)
      if (rs[i].name == "relaunch") { first_relaunch = i; break; }
    REQUIRE(first_relaunch < rs.size());
    REQUIRE(rl.size() > first_relaunch);
    for (size_t i = 0; i + 1 < first_relaunch; ++i) {
      CHECK(rs[i].name == rl[i].name);
      CHECK(std::fabs(rs[i].t.seconds(stick.period()) - rl[i].t.seconds(limit.period())) < 1e-9);
    }
  }

  TEST_CASE("limit rule on the side wall: a relaunch that cannot leave slides (flagged), no relaunch chain") {
    auto prm = drum(0.03, 3.5);
    prm.mu_inf_impact = hybrid::models::MuInfImpact::Limit;
    const DrumTablet model(prm);
    TightCvode backend;
    const auto run = run_tablet(model, backend, 0.0, 0.5);
    CHECK(run.trajectory.events.size() < 100);
    CHECK(events_named(run.trajectory, "relaunch").size() < 10);
  }
}
