// The `coulomb` impact rule (MODEL.md "Impact friction"): v_t' = v_t - sign(v_t) min(|v_t|, mu P),
// P = (1 + e) v_n. Checked against its closed form on synthetic landings, its limits (mu -> 0 is
// `kept`, mu -> inf approaches `stick`), a long-double oracle of the three modes with this reset
// written here (sharing no code with the model), and its Jacobian against differences. The same
// for `floor`, v_t' = sign(v_t) max(|v_t| - mu P, k |v_t|), whose k = 0 is coulomb and k = 1 kept.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <string>
#include <tuple>
#include <vector>

#include "hybrid/models/tablet_run.hpp"
#include "tests/hybrid/backends.hpp"
#include "tests/hybrid/drum_helpers.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat;
using namespace vibrocoat::test;
using hybrid::Transition;
using hybrid::Vec;
using hybrid::models::ImpactFriction;
using hybrid::models::kFlight;
using hybrid::models::kRest;
using hybrid::models::kSlide;
using hybrid::models::run_tablet;

namespace {

/// The rule written out: a landing with |v_t| <= mu P sticks, else it keeps v_t - sign(v_t) mu P.
double coulomb_closed_form(double vt, double P, double mu) {
  if (std::fabs(vt) <= mu * P) return 0.0;
  return vt > 0 ? vt - mu * P : vt + mu * P;
}

/// floor written out: slips through to v_t - sign(v_t) mu P where that keeps more than k |v_t|,
/// else keeps k v_t.
double floor_closed_form(double vt, double P, double mu, double k) {
  const double slipped = std::fabs(vt) - mu * P;
  return (slipped > k * std::fabs(vt) ? slipped : k * std::fabs(vt)) * (vt < 0 ? -1 : 1);
}

DrumTabletParams floor_rule(DrumTabletParams p, double k) {
  p.impact_friction = ImpactFriction::Floor;
  p.impact_tangential_floor = k;
  return p;
}

/// The relative velocity (tangential, normal inward) just after a transition at t from the wall
/// point psi: 0 at rest, R dpsi/dt on a slide, the flight's relative velocity on a relaunch or
/// rebound.
std::pair<double, double> after_reset(const DrumTablet& m, double t, double psi, const Transition& tr) {
  if (tr.mode == kRest) return {0.0, 0.0};
  if (tr.mode == kSlide) return {m.params().R * tr.x[1], 0.0};
  const auto v = m.relative_velocity(kFlight, t, tr.x, tr.p);
  return {v.x * std::cos(psi) + v.y * std::sin(psi), -v.x * std::sin(psi) + v.y * std::cos(psi)};
}

/// A flight on the wall point psi at t moving with relative tangential velocity vt (m/s) and
/// normal speed vn into the wall: what the impact guard fires on.
Transition landing(const DrumTablet& m, double t, double psi, double vt, double vn) {
  return m.leave_wall(t, psi, vt / m.params().R, -vn);
}

/// Checks the impact reset's Jacobian in the flight-velocity columns against central differences
/// of the reset at two landings (t, psi, normal speed vn into the wall) whose tangential velocity
/// is vt_border - 1e-7 m/s (side 0) and vt_border + 1e-7 m/s (side 1), each required on its side
/// of the slip margin's zero; returns the jump of those columns between the sides (the kink).
double check_reset_jacobian_either_side(const DrumTablet& model, double t, double psi, double vn,
                                        double vt_border) {
  Vec col[2][2];
  for (int side = 0; side < 2; ++side) {
    const double vt = vt_border + (side ? 1e-7 : -1e-7);
    const Transition in = landing(model, t, psi, vt, vn);
    REQUIRE(model.impact_slip_margin(t, in.x, in.p) * (side ? 1 : -1) > 0);
    const hybrid::Mat J = model.reset_jacobian(kFlight, 0, t, in.x, in.p);
    for (int c = 0; c < 2; ++c) {
      const int j = 1 + 2 + c;  // y = (t, z (2), w (2), s, p): the flight velocity
      // Keeps the side: the margin is >= 3.4e-8 m/s (1e-7 (1 - k), k <= 0.66), moved by < 1e-9.
      const double h = 1e-9;
      auto at = [&](double d) {
        Vec x = in.x;
        x[2 + c] += d;
        const Transition out = model.reset(kFlight, 0, t, x, in.p);
        return hybrid::extended_state(t, out.x, out.p);
      };
      const Vec fd = (at(h) - at(-h)) / (2 * h);
      col[side][c] = J.col(j);
      CAPTURE(side);
      CAPTURE(c);
      // Round-off of the difference ~ 1e-16 |y| / h ~ 1e-7 (|y| <= 1 m/s, 1 m).
      for (int r = 0; r < fd.size(); ++r) CHECK_NEAR(J(r, j), fd[r], 1e-6, 1e-6);
    }
  }
  return (col[0][0] - col[1][0]).norm() + (col[0][1] - col[1][1]).norm();
}

/// Resets landings at phases 0.1, 0.35 and 0.8 of the period, wall points psi 0, 0.3 and -0.2,
/// normal speeds vn 0.05 and 0.3 m/s and v_t = +-ratio mu vn, and checks what every impact rule
/// keeps: the impact is the first event, a rebound leaves at e v_n, and the kinetic energy relative
/// to the wall never rises (1e-12 relative, 1e-14 m/s: the rotations to and from the inertial
/// frame round at ~1e-16 of the velocities). `rule(vt, P, vt_after)` checks the rule's own
/// tangential law, P = (1 + e) v_n.
void check_landings(const DrumTablet& model, std::initializer_list<double> ratios,
                    const std::function<void(double, double, double)>& rule) {
  const double T = model.period(), e = model.params().restitution, mu = model.params().mu;
  for (double phase : {0.1, 0.35, 0.8})
    for (double psi : {0.0, 0.3, -0.2})
      for (double vn : {0.05, 0.3})
        for (double ratio : ratios)
          for (double sgn : {1.0, -1.0}) {
            const double t = phase * T, vt = sgn * ratio * mu * vn;
            CAPTURE(e);
            CAPTURE(phase);
            CAPTURE(psi);
            CAPTURE(vn);
            CAPTURE(vt);
            const Transition in = landing(model, t, psi, vt, vn);
            const Transition out = model.reset(kFlight, 0, t, in.x, in.p);
            const auto [vt_after, vn_after] = after_reset(model, t, psi, out);
            rule(vt, (1 + e) * vn, vt_after);
            if (out.mode == kFlight && out.events.back().name == "rebound")
              CHECK_NEAR(vn_after, e * vn, 1e-12, 1e-14);
            CHECK(vt_after * vt_after + vn_after * vn_after <= (vt * vt + vn * vn) * (1 + 1e-12));
            CHECK(out.events.front().name == "impact");
          }
}

// ---- The oracle: the three modes in long double, from Newton's law in the rocking frame ----
using LD = long double;

struct OracleEvent {
  std::string name;
  LD t;
};

struct Oracle {
  LD R, g, mu, eps, w;
  LD k = -1;  // floor's kept fraction; < 0: the coulomb reset
  LD T() const { return 2 * 3.14159265358979323846264338327950288L / w; }
  LD th(LD t) const { return eps * std::sin(w * t); }
  LD th1(LD t) const { return eps * w * std::cos(w * t); }
  LD th2(LD t) const { return -eps * w * w * std::sin(w * t); }
  // Normal force per unit mass on the wall at psi sliding at dpsi/dt = v, and the tangential
  // force without friction (as in test_slide_oracle.cpp).
  LD normal(LD t, LD psi, LD v) const {
    return R * v * v + g * std::cos(psi + th(t)) + R * th2(t) * std::cos(psi) +
           R * th1(t) * th1(t) * (1 + std::sin(psi)) + 2 * R * th1(t) * v;
  }
  LD drive(LD t, LD psi) const {
    return -g * std::sin(psi + th(t)) - R * th2(t) * (1 + std::sin(psi)) +
           R * th1(t) * th1(t) * std::cos(psi);
  }
  // Inertial geometry: the pivot at the origin, the centre R (cos th, sin th).
  void wall_point(LD t, LD psi, LD& x, LD& y) const {
    const LD X = R + R * std::sin(psi), Y = -R * std::cos(psi), c = std::cos(th(t)), s = std::sin(th(t));
    x = c * X - s * Y;
    y = s * X + c * Y;
  }

  std::vector<OracleEvent> events;
  int sticking_impacts = 0, slipping_impacts = 0;

  // Earliest root in (a, b] of f falling through 0, sampled at n points then bisected.
  static LD first_fall(const std::function<LD(LD)>& f, LD a, LD b, int n) {
    LD t0 = a, f0 = f(a);
    for (int k = 1; k <= n; ++k) {
      const LD t1 = a + (b - a) * k / n, f1 = f(t1);
      if (f0 > 0 && f1 <= 0) return bisect([&](long double s) { return f(s); }, t0, t1);
      t0 = t1;
      f0 = f1;
    }
    return -1;
  }

  void run(LD t_end) {
    LD t = 0, psi = 0, v = 0;
    // mode: 0 rest, 1 slide (dir), 2 flight (x, vx, ...)
    int mode = 0;
    LD dir = 1, fx = 0, fy = 0, fvx = 0, fvy = 0;
    auto launch = [&](LD tl, LD ps, LD wv) {  // relative tangential R wv, normal 0
      wall_point(tl, ps, fx, fy);
      const LD c = std::cos(th(tl)), s = std::sin(th(tl));
      const LD rx = R * wv * std::cos(ps), ry = R * wv * std::sin(ps);
      fvx = c * rx - s * ry - th1(tl) * fy;
      fvy = s * rx + c * ry + th1(tl) * fx;
      mode = 2;
      t = tl;
    };
    // Contact at psi with tangential speed wv (after the impact's reset).
    auto contact = [&](LD tc, LD ps, LD wv) {
      t = tc;
      psi = ps;
      if (wv != 0) {
        if (normal(tc, ps, wv) < 0) {
          events.push_back({"relaunch", tc});
          launch(tc, ps, wv);
        } else {
          mode = 1;
          v = wv;
          dir = wv > 0 ? 1 : -1;
        }
        return;
      }
      const LD N = normal(tc, ps, 0), D = drive(tc, ps);
      if (N < 0) {
        events.push_back({"relaunch", tc});
        launch(tc, ps, 0);
      } else if (std::fabs(D) > mu * N) {
        events.push_back({"slip", tc});
        mode = 1;
        v = 0;
        dir = D > 0 ? 1 : -1;
      } else {
        mode = 0;
      }
    };
    const LD h = 2e-7L;  // slide RK4 step (as in test_slide_oracle.cpp)
    while (t < t_end) {
      if (mode == 0) {
        const LD ps = psi, b = std::min(t + T(), t_end + T());
        const LD tl = first_fall([&](LD s) { return normal(s, ps, 0); }, t, b, 2000);
        const LD tsl = first_fall([&](LD s) { return mu * normal(s, ps, 0) - std::fabs(drive(s, ps)); }, t, b, 2000);
        if (tl < 0 && tsl < 0) { t = b; continue; }
        if (tl >= 0 && (tsl < 0 || tl <= tsl)) {
          events.push_back({"liftoff", tl});
          launch(tl, ps, 0);
        } else {
          events.push_back({"slip", tsl});
          t = tsl;
          mode = 1;
          v = 0;
          dir = drive(tsl, ps) > 0 ? 1 : -1;
        }
      } else if (mode == 1) {
        auto acc = [&](LD s, LD x, LD dx) { return (drive(s, x) - dir * mu * normal(s, x, dx)) / R; };
        for (long k = 0;; ++k) {
          const LD a1 = acc(t, psi, v), x1 = v;
          const LD a2 = acc(t + h / 2, psi + h / 2 * x1, v + h / 2 * a1), x2 = v + h / 2 * a1;
          const LD a3 = acc(t + h / 2, psi + h / 2 * x2, v + h / 2 * a2), x3 = v + h / 2 * a2;
          const LD a4 = acc(t + h, psi + h * x3, v + h * a3), x4 = v + h * a3;
          const LD pn = psi + h / 6 * (x1 + 2 * x2 + 2 * x3 + x4), vn = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
          const LD n0 = normal(t, psi, v), n1 = normal(t + h, pn, vn);
          if (k > 0 && (dir * vn <= 0 || n1 <= 0)) {
            const bool stop = dir * vn <= 0 && (n1 > 0 || v / (v - vn) < n0 / (n0 - n1));
            const LD s = stop ? v / (v - vn) : n0 / (n0 - n1);
            const LD te = t + s * h, pe = psi + s * (pn - psi), ve = v + s * (vn - v);
            if (!stop) {
              events.push_back({"liftoff", te});
              launch(te, pe, ve);
            } else {
              const LD N = normal(te, pe, 0), D = drive(te, pe);
              if (N < 0) {
                events.push_back({"liftoff", te});
                launch(te, pe, 0);
              } else if (std::fabs(D) <= mu * N) {
                events.push_back({"stick", te});
                contact(te, pe, 0);
              } else {
                events.push_back({"reverse", te});
                t = te;
                psi = pe;
                v = 0;
                dir = -dir;
              }
            }
            break;
          }
          t += h;
          psi = pn;
          v = vn;
          if (t > t_end) return;
        }
      } else {
        const LD t0 = t, x0 = fx, y0 = fy, vx0 = fvx, vy0 = fvy;
        auto gap = [&](LD s) {
          const LD tau = s - t0, x = x0 + vx0 * tau, y = y0 + vy0 * tau - g * tau * tau / 2;
          const LD dx = x - R * std::cos(th(s)), dy = y - R * std::sin(th(s));
          return R - std::sqrt(dx * dx + dy * dy);
        };
        const LD ti = first_fall(gap, t0 + 1e-4L * T(), t0 + 3 * T(), 6000);
        REQUIRE(ti > 0);
        const LD tau = ti - t0, x = x0 + vx0 * tau, y = y0 + vy0 * tau - g * tau * tau / 2;
        const LD vx = vx0, vy = vy0 - g * tau;
        const LD c = std::cos(th(ti)), s = std::sin(th(ti));
        const LD X = c * x + s * y, Y = -s * x + c * y;
        const LD ps = std::atan2(X - R, -Y);
        const LD ux = vx + th1(ti) * y, uy = vy - th1(ti) * x;  // v minus the frame's velocity
        const LD rx = c * ux + s * uy, ry = -s * ux + c * uy;   // in the drum frame
        const LD v_n = -(-std::sin(ps) * rx + std::cos(ps) * ry);
        const LD v_t = std::cos(ps) * rx + std::sin(ps) * ry;
        events.push_back({"impact", ti});
        LD vt2;
        if (k >= 0) {  // floor: the larger of what slipping through and the floor keep
          const LD slipped = std::fabs(v_t) - mu * v_n, kept = k * std::fabs(v_t);
          (slipped > kept ? slipping_impacts : sticking_impacts)++;
          vt2 = (slipped > kept ? slipped : kept) * (v_t < 0 ? -1 : 1);
        } else if (std::fabs(v_t) <= mu * v_n) {
          ++sticking_impacts;
          vt2 = 0;
        } else {
          ++slipping_impacts;
          vt2 = v_t > 0 ? v_t - mu * v_n : v_t + mu * v_n;
        }
        contact(ti, ps, vt2 / R);
      }
    }
  }
};

/// Runs the tablet with prm on a fresh backend B over [0, t_end] s and checks its events, their
/// names and their times within 1e-9 s, against the oracle of the same parameters (floor's k
/// where prm is the floor rule); returns the oracle for its impact counts.
template <class B>
Oracle check_against_oracle(const DrumTabletParams& prm, double t_end) {
  const DrumTablet model(prm);
  B backend;
  const auto run = run_tablet(model, backend, 0.0, t_end);
  Oracle o{prm.R, prm.g, prm.mu, prm.a_over_R, std::sqrt(static_cast<LD>(prm.Fr) * prm.g / (prm.a_over_R * prm.R))};
  if (prm.impact_friction == ImpactFriction::Floor) o.k = prm.impact_tangential_floor;
  o.run(t_end);
  std::vector<const hybrid::EventRecord*> ev;
  for (const auto& e : run.trajectory.events)
    if (e.kind >= 0) ev.push_back(&e);
  while (!o.events.empty() && o.events.back().t > t_end) o.events.pop_back();
  MESSAGE(prm.a_over_R << " " << prm.Fr << " " << prm.mu << ": " << ev.size() << " events, impacts "
                       << (o.k < 0 ? "sticking " : "keeping k v_t ") << o.sticking_impacts
                       << ", slipping through " << o.slipping_impacts);
  REQUIRE(ev.size() == o.events.size());
  for (size_t i = 0; i < ev.size(); ++i) {
    CAPTURE(i);
    CHECK(ev[i]->name == o.events[i].name);
    CHECK_NEAR(ev[i]->t.seconds(model.period()), static_cast<double>(o.events[i].t), 0.0, 1e-9);
  }
  return o;
}

}  // namespace

TEST_SUITE("hybrid.impact_friction") {
  TEST_CASE("coulomb landings: |v_t| <= mu P sticks, |v_t| > mu P keeps v_t - sign(v_t) mu P with "
            "P = (1 + e) v_n, and the kinetic energy relative to the wall never rises") {
    const double mu = 0.4;
    int sticks = 0, slips = 0;
    for (double e : {0.0, 0.5}) {
      auto prm = drum(0.03, 3.0, mu);
      prm.restitution = e;
      // P = (1 + e) v_n: ratio 1.2 and 1.45 stick at e = 0.5 but slip at e = 0.
      const auto coulomb_law = [&](double vt, double P, double vt_after) {
        const double expected = coulomb_closed_form(vt, P, mu);
        (expected == 0 ? sticks : slips)++;
        CHECK_NEAR(vt_after, expected, 1e-12, 1e-14);
        CHECK(vt_after * (vt > 0 ? 1 : -1) >= -1e-14);  // never reversed (beyond round-off)
      };
      check_landings(DrumTablet(prm), {0.2, 0.9, 1.2, 1.45, 3.0}, coulomb_law);
    }
    CHECK(sticks > 0);
    CHECK(slips > 0);
  }

  TEST_CASE("coulomb_impact is the closed form, and kept keeps v_t at finite mu") {
    for (double vt : {-2.0, -0.3, -0.1, 0.0, 0.05, 0.11, 1.0})
      for (double P : {0.0, 0.1, 0.5})
        for (double mu : {0.0, 0.2, 0.9}) CHECK(hybrid::models::coulomb_impact(vt, P, mu) == coulomb_closed_form(vt, P, mu));
    auto prm = drum(0.03, 3.0, 0.4);
    prm.impact_friction = ImpactFriction::Kept;
    const DrumTablet model(prm);
    const double t = 0.2 * model.period();
    const Transition out = model.reset(kFlight, 0, t, landing(model, t, 0.1, 0.05, 0.3).x,
                                       landing(model, t, 0.1, 0.05, 0.3).p);
    CHECK_NEAR(after_reset(model, t, 0.1, out).first, 0.05, 1e-12, 1e-14);
  }

  TEST_CASE("limits: coulomb at mu 1e-12 equals kept to 1e-9 rad, and at mu 1e3 and 1e6 it approaches "
            "stick on the Fig. 8 grid (a/R 0.01-0.05, Fr 1-4, definition A) like 1 / mu: within "
            "1e-3 and 1e-6 sqrt(g/R)") {
    for (const auto& row : {std::pair{0.03, 3.0}, std::pair{0.02, 2.0}, std::pair{0.03, 5.0}}) {
      const double aR = row.first, Fr = row.second;  // not bound: clang 14 cannot capture bindings (CAPTURE)
      CAPTURE(aR);
      CAPTURE(Fr);
      auto coulomb = drum(aR, Fr, 1e-12), kept = coulomb;
      kept.impact_friction = ImpactFriction::Kept;
      TightCvode a, b;
      const auto rc = run_tablet(DrumTablet(coulomb), a, 0.0, 0.5);
      const auto rk = run_tablet(DrumTablet(kept), b, 0.0, 0.5);
      REQUIRE(rc.trajectory.events.size() == rk.trajectory.events.size());
      CHECK_NEAR(rc.psi_end, rk.psi_end, 0.0, 1e-9);
    }
    // Where the stick run meets the mu = inf singular lift-off high on the side wall (its
    // documented N = 0+ frictionless slide, events flagged ambiguous), the finite-mu slide is
    // another motion at every mu: those points are counted, not compared.
    double distance[2] = {0, 0};
    const double mus[2] = {1e3, 1e6};
    int singular = 0;
    for (double Fr : {1.0, 2.0, 3.0, 4.0})
      for (double aR : {0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05}) {
        Analytic s;
        const auto stick = run_tablet(DrumTablet(drum(aR, Fr)), s, 0.0, 0.5);
        if (std::any_of(stick.trajectory.events.begin(), stick.trajectory.events.end(),
                        [](const auto& e) { return e.ambiguous; })) {
          ++singular;
          continue;
        }
        for (int k = 0; k < 2; ++k) {
          Analytic c;
          const double w = run_tablet(DrumTablet(drum(aR, Fr, mus[k])), c, 0.0, 0.5).omega_circ_normalized;
          distance[k] = std::max(distance[k], std::fabs(w - stick.omega_circ_normalized));
        }
      }
    MESSAGE("max |omega_A(coulomb) - omega_A(stick)| / sqrt(g/R) on the Fig. 8 grid: "
            << distance[0] << " at mu 1e3, " << distance[1] << " at mu 1e6 (" << singular
            << " of 36 points reach the mu = inf singular case)");
    // Measured 2.4e-4 and 2.5e-7: the distance falls like 1 / mu (the slip before each lift-off,
    // where |F| > mu N, lasts ~ 1 / mu); bounds at 4x the measured values.
    CHECK(singular <= 8);
    CHECK(distance[0] < 1e-3);
    CHECK(distance[1] < 1e-6);
    CHECK(distance[1] < 1e-2 * distance[0]);
  }

  TEST_CASE_TEMPLATE("a coulomb trajectory at mu 0.4 has the events, at the times within 1e-9 s, of a "
                     "long-double oracle of rest, slide and flight with the coulomb reset",
                     B, TightCvode, Analytic) {
    for (const auto& row : {std::pair{0.03, 3.0}, std::pair{0.02, 2.0}}) {
      const double aR = row.first, Fr = row.second;  // not bound: clang 14 cannot capture bindings (CAPTURE)
      CAPTURE(aR);
      CAPTURE(Fr);
      const Oracle o = check_against_oracle<B>(drum(aR, Fr, 0.4), 0.2);
      CHECK(o.slipping_impacts + o.sticking_impacts > 0);
    }
  }

  TEST_CASE("the coulomb impact's reset Jacobian is the difference on the state's side of "
            "|v_t| = mu P (a rebound follows on both sides, so only the side tells them apart)") {
    auto prm = drum(0.03, 3.0, 0.4);
    prm.restitution = 0.5;
    const DrumTablet model(prm);
    const double t = 0.3 * model.period(), psi = 0.2, vn = 0.3, P = 1.5 * vn;
    // Side 0 sticks, side 1 slips through.
    const double jump = check_reset_jacobian_either_side(model, t, psi, vn, prm.mu * P);
    // The kink: the two sides' columns differ by O(1).
    CHECK(jump > 0.1);
  }
}

TEST_SUITE("hybrid.impact_friction") {
  TEST_CASE("floor landings: |v_t| (1 - k) <= mu P keeps k v_t, beyond it keeps v_t - sign(v_t) mu P "
            "with P = (1 + e) v_n, and the kinetic energy relative to the wall never rises") {
    const double mu = 0.4, k = 0.66;
    int keeps = 0, slips = 0;
    for (double e : {0.0, 0.5}) {
      auto prm = floor_rule(drum(0.03, 3.0, mu), k);
      prm.restitution = e;
      // v_t / (mu v_n); the border is at 1 / (1 - k) = 2.94 (e = 0) and 4.41 (e = 0.5).
      const auto floor_law = [&](double vt, double P, double vt_after) {
        const bool slip = std::fabs(vt) * (1 - k) > mu * P;
        (slip ? slips : keeps)++;
        const double expected = slip ? vt - (vt > 0 ? 1 : -1) * mu * P : k * vt;
        CHECK_NEAR(vt_after, expected, 1e-12, 1e-14);
        CHECK(vt_after * (vt > 0 ? 1 : -1) >= k * std::fabs(vt) * (1 - 1e-12));  // the floor
      };
      check_landings(DrumTablet(prm), {0.2, 1.2, 2.8, 3.1, 4.3, 4.5, 8.0}, floor_law);
    }
    CHECK(keeps > 0);
    CHECK(slips > 0);
  }

  TEST_CASE("floor_impact is the closed form on both sides of |v_t| (1 - k) = mu P and on it, k = 0 "
            "equals coulomb_impact exactly (==) and k = 1 keeps v_t exactly") {
    int keeps = 0, slips = 0;
    for (double P : {0.0, 0.1, 0.5})
      for (double mu : {0.0, 0.2, 0.9})
        for (double k : {0.0, 0.3, 0.66, 0.83, 1.0}) {
          std::vector<double> vts = {-2.0, -0.3, -0.1, 0.0, 0.05, 0.11, 1.0};
          if (k < 1 && mu * P > 0)  // on the border and 1 ulp either side of it
            for (double sgn : {1.0, -1.0}) {
              const double b = sgn * mu * P / (1 - k);
              vts.insert(vts.end(), {b, std::nextafter(b, 0.0), std::nextafter(b, 2 * b)});
            }
          for (double vt : vts) {
            CAPTURE(vt);
            CAPTURE(P);
            CAPTURE(mu);
            CAPTURE(k);
            const double f = hybrid::models::floor_impact(vt, P, mu, k);
            CHECK(f == floor_closed_form(vt, P, mu, k));
            (hybrid::models::floor_impact_margin(vt, P, mu, k) > 0 ? slips : keeps)++;
            if (k == 0) CHECK(f == hybrid::models::coulomb_impact(vt, P, mu));
            if (k == 1) CHECK(f == vt);
            CHECK(std::fabs(f) <= std::fabs(vt));
          }
        }
    CHECK(keeps > 0);
    CHECK(slips > 0);
  }

  TEST_CASE("floor with k = 0 runs the coulomb trajectory and with k = 1 the kept one, event for "
            "event and to the last bit") {
    for (const auto& row : {std::tuple{0.03, 3.0, 0.4}, std::tuple{0.02, 2.0, 0.9}, std::tuple{0.03, 5.0, 0.1}}) {
      const double aR = std::get<0>(row), Fr = std::get<1>(row), mu = std::get<2>(row);  // not bound: clang 14 cannot capture bindings (CAPTURE)
      CAPTURE(aR);
      CAPTURE(Fr);
      CAPTURE(mu);
      for (double k : {0.0, 1.0}) {
        auto other = drum(aR, Fr, mu);
        if (k == 1) other.impact_friction = ImpactFriction::Kept;
        Analytic a, b;
        const auto rf = run_tablet(DrumTablet(floor_rule(drum(aR, Fr, mu), k)), a, 0.0, 0.5);
        const auto ro = run_tablet(DrumTablet(other), b, 0.0, 0.5);
        REQUIRE(rf.trajectory.events.size() == ro.trajectory.events.size());
        for (size_t i = 0; i < rf.trajectory.events.size(); ++i) {
          CHECK(rf.trajectory.events[i].name == ro.trajectory.events[i].name);
          CHECK(rf.trajectory.events[i].t.tau == ro.trajectory.events[i].t.tau);
        }
        CHECK(rf.psi_end == ro.psi_end);
      }
    }
  }

  TEST_CASE_TEMPLATE("a floor trajectory (k 0.66) has the events, at the times within 1e-9 s, of a "
                     "long-double oracle of rest, slide and flight with the floor reset",
                     B, TightCvode, Analytic) {
    int keeping = 0, slipping = 0;
    for (const auto& row : {std::tuple{0.03, 3.0, 0.4}, std::tuple{0.02, 2.0, 0.1}, std::tuple{0.03, 2.6, 0.1}}) {
      const double aR = std::get<0>(row), Fr = std::get<1>(row), mu = std::get<2>(row);  // not bound: clang 14 cannot capture bindings (CAPTURE)
      CAPTURE(aR);
      CAPTURE(Fr);
      CAPTURE(mu);
      const Oracle o = check_against_oracle<B>(floor_rule(drum(aR, Fr, mu), 0.66), 0.2);
      keeping += o.sticking_impacts;
      slipping += o.slipping_impacts;
    }
    CHECK(keeping > 0);
    CHECK(slipping > 0);
  }

  TEST_CASE("the floor impact's reset Jacobian is the difference on the state's side of "
            "|v_t| (1 - k) = mu P, and differs across it (dv_t'/dv_t is k on one side, 1 on the other)") {
    auto prm = floor_rule(drum(0.03, 3.0, 0.4), 0.66);
    prm.restitution = 0.5;  // a rebound follows on both sides
    const DrumTablet model(prm);
    const double t = 0.3 * model.period(), psi = 0.2, vn = 0.3, P = 1.5 * vn;
    // Side 0 keeps k v_t, side 1 slips through.
    const double vt_border = prm.mu * P / (1 - prm.impact_tangential_floor);
    const double jump = check_reset_jacobian_either_side(model, t, psi, vn, vt_border);
    CHECK(jump > 0.1);
  }
}
