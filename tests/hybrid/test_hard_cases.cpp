// MODEL.md's hard cases, one TEST_CASE each (numbered as there).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tests/support/near.hpp"
#include "hybrid/analytic_backend.hpp"
#include "hybrid/simulator.hpp"
#include "hybrid/event_isolation.hpp"
#include "tests/hybrid/backends.hpp"
#include "tests/hybrid/drum_helpers.hpp"

using namespace vibrocoat;
using namespace vibrocoat::test;
using hybrid::models::kFlight;
using hybrid::models::kRest;
using hybrid::models::kSlide;
using hybrid::models::run_tablet;

namespace {

// Flights as (lift-off or relaunch time, impact time) pairs, in order.
std::vector<std::pair<double, double>> flights(const hybrid::Trajectory& tr, double T) {
  std::vector<std::pair<double, double>> out;
  double start = -1;
  for (const auto& e : tr.events) {
    if (e.mode_after == kFlight && (e.name == "liftoff" || e.name == "relaunch")) start = e.t.seconds(T);
    if (e.name == "impact") {
      REQUIRE(start >= 0);
      out.emplace_back(start, e.t.seconds(T));
      start = -1;
    }
  }
  return out;
}

}  // namespace

TEST_SUITE("hybrid.hard_cases") {
  TEST_CASE_TEMPLATE("1. grazing lift-off 1e-6 and 1e-3 above threshold: every micro-flight's impact is found once", B,
                     TightCvode, Analytic) {
    const double eps = 0.03;
    for (double rel : {1e-6, 1e-3}) {
      const double Fr = std::cos(eps) * (1 + rel);  // exact threshold at the bottom: Fr = cos(a/R)
      const DrumTablet model(drum(eps, Fr));
      B backend;
      const double T = model.period();
      const auto run = run_tablet(model, backend, 0.0, 5 * T);
      const auto f = flights(run.trajectory, T);
      // One lift-off per cycle; a landing still inside the (tiny) lift-off window relaunches.
      const auto liftoffs = events_named(run.trajectory, "liftoff").size();
      CHECK(liftoffs >= 4);
      CHECK(liftoffs <= 6);
      CHECK(f.size() == liftoffs + events_named(run.trajectory, "relaunch").size());
      for (const auto& [tl, ti] : f) {
        CHECK(ti > tl);
        CHECK(ti - tl < 0.05 * T);  // grazing: a tiny fraction of a period
      }
    }
  }

  TEST_CASE("1b. grazing flights: cvode and analytic agree on the flight durations to 1e-9 s") {
    const double eps = 0.03, Fr = std::cos(eps) * (1 + 1e-3);
    const DrumTablet model(drum(eps, Fr));
    TightCvode a;
    Analytic b;
    const double T = model.period();
    const auto fa = flights(run_tablet(model, a, 0.0, 3 * T).trajectory, T);
    const auto fb = flights(run_tablet(model, b, 0.0, 3 * T).trajectory, T);
    REQUIRE(fa.size() == fb.size());
    for (size_t i = 0; i < fa.size(); ++i)
      CHECK(std::fabs((fa[i].second - fa[i].first) - (fb[i].second - fb[i].first)) < 1e-9);
  }

  TEST_CASE("1c. a landing that touches the wall, separates and lands again within one guard "
            "sample (0.013 cycles below the wall, mu 0.4): the analytic backend reports the first "
            "touch, where cvode does, and the flight's exact gap is positive before it") {
    hybrid::models::DrumTabletParams prm;
    prm.a_over_R = 0.03;
    prm.Fr = 4.6519792944;
    prm.mu = 0.4;
    const DrumTablet model(prm);
    const double omega = model.kinematics().omega(), T = model.period();
    // Placed sliding at psi 0 with dpsi/dt = u at this phase: relaunched at once (a
    // frozen-position map start of the bifurcation module at this Fr).
    hybrid::Vec x0(2), p0(2);
    x0 << 0.0, -2.56787249317667;
    p0 << -1.0, 0.0;
    const hybrid::TimePoint start{0, 0.221425528060785 / omega}, end{2, 0.0};
    Analytic a;
    TightCvode c;
    const hybrid::Trajectory ta = hybrid::Simulator(model, a).run(kSlide, x0, p0, start, end, {});
    const hybrid::Trajectory tc = hybrid::Simulator(model, c).run(kSlide, x0, p0, start, end, {});
    const auto fa = flights(ta, T), fc = flights(tc, T);
    REQUIRE(!fa.empty());
    REQUIRE(!fc.empty());
    // Both resolve the touch to round-off; cvode's rtol 1e-12 puts its time within ~1e-12 s.
    CHECK_NEAR(fa[0].second, fc[0].second, 0.0, 1e-9);
    // The exact flight, sampled densely up to the reported impact: the gap never closes before.
    const auto launch = std::find_if(ta.events.begin(), ta.events.end(),
                                     [](const auto& e) { return e.name == "relaunch"; });
    REQUIRE(launch != ta.events.end());
    const double t0 = launch->t.seconds(T), t1 = fa[0].second;
    hybrid::Vec x;
    double g[1], lowest = 1.0;
    for (int k = 1; k < 20000; ++k) {
      const double t = t0 + (t1 - t0) * k / 20000.0;
      model.exact_flow(kFlight, launch->t.tau, launch->x_after, launch->p_after,
                       launch->t.tau + (t - t0), x);
      model.guard_values(kFlight, launch->t.tau + (t - t0), x.data(), launch->p_after, g);
      lowest = std::min(lowest, g[0]);
    }
    CHECK(lowest > 0);
  }

  TEST_CASE("2. near Fr = 1 the exact lift-off condition decides: a/R 0.05 hops at Fr 0.999, not at 0.99 or 0.9") {
    auto liftoffs = [](double Fr) {
      const DrumTablet model(drum(0.05, Fr));
      TightCvode backend;
      return events_named(run_tablet(model, backend, 0.0, 4 * model.period()).trajectory, "liftoff").size();
    };
    CHECK(liftoffs(0.999) >= 3);
    CHECK(liftoffs(0.99) == 0);
    CHECK(liftoffs(0.9) == 0);
    // At exactly Fr = cos(a/R), N only touches zero at s = pi/2: the exact sign says no lift-off.
    CHECK(liftoffs(std::cos(0.05)) == 0);
  }

  TEST_CASE("3. landing inside the lift-off window relaunches at once, with no event loop") {
    bool seen = false;
    for (double Fr : {3.0, 4.0, 5.0, 6.0}) {
      const DrumTablet model(drum(0.03, Fr));
      TightCvode backend;
      const double T = model.period();
      const auto run = run_tablet(model, backend, 0.0, 0.5);
      const auto& ev = run.trajectory.events;
      for (size_t i = 0; i + 1 < ev.size(); ++i) {
        if (ev[i].name != "relaunch") continue;
        seen = true;
        CHECK(ev[i - 1].name == "impact");  // the relaunch happens at the impact instant
        CHECK(ev[i].mode_after == kFlight);
        CHECK(ev[i + 1].t.seconds(T) > ev[i].t.seconds(T));
      }
      CHECK(ev.size() < 200);
    }
    CHECK(seen);
  }

  TEST_CASE("4. mu at the slip threshold: no rest/slide chattering") {
    const auto base = drum(0.03, 0.8, 1.0);
    const DrumTablet probe(base);
    const auto& kin = probe.kinematics();
    const double psi0 = 0.2, T = probe.period();
    // The largest |F|/N over a cycle at rest, by dense search then golden refinement.
    auto ratio = [&](double t) { return std::fabs(kin.tangential_rest(t, psi0)) / kin.normal_rest(t, psi0); };
    double best_t = 0;
    for (int k = 0; k < 4000; ++k) best_t = ratio(k * T / 4000) > ratio(best_t) ? k * T / 4000 : best_t;
    double lo = best_t - T / 4000, hi = best_t + T / 4000;
    for (int k = 0; k < 200; ++k) {
      const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
      (ratio(m1) > ratio(m2) ? hi : lo) = ratio(m1) > ratio(m2) ? m2 : m1;
    }
    const double mu_star = ratio(0.5 * (lo + hi));
    auto slips = [&](double mu) {
      auto prm = base;
      prm.mu = mu;
      const DrumTablet model(prm);
      TightCvode backend;
      const auto run = run_tablet(model, backend, psi0, 6 * T);
      return std::make_pair(events_named(run.trajectory, "slip").size(), run.trajectory.events.size());
    };
    CHECK(slips(mu_star * (1 + 1e-9)).first == 0);
    const auto at = slips(mu_star);
    CHECK(at.second < 6 * 4 + 2);  // at most a slip/stick pair per touch
    CHECK(slips(mu_star * (1 - 1e-3)).first >= 5);
  }

  TEST_CASE("5a. mu = 0: pure sliding, the tablet never rests after the start") {
    const DrumTablet model(drum(0.03, 0.8, 0.0));
    TightCvode backend;
    const auto run = run_tablet(model, backend, 0.0, 0.5);
    CHECK(events_named(run.trajectory, "stick").empty());
    CHECK(!events_named(run.trajectory, "reverse").empty());
    CHECK(run.trajectory.final_mode == kSlide);
  }

  TEST_CASE("5b. mu = inf: the tablet never slides except in the flagged singular case") {
    const DrumTablet model(drum(0.03, 3.0));
    TightCvode backend;
    const auto run = run_tablet(model, backend, 0.0, 0.5);
    long unflagged_slips = 0;
    for (const auto& e : run.trajectory.events)
      if (e.name == "slip" && !e.ambiguous) ++unflagged_slips;
    CHECK(unflagged_slips == 0);
    // the half second is hopping (one lift-off and one impact per cycle at Fr 3), not idle
    CHECK(events_named(run.trajectory, "liftoff").size() >= 5);
    CHECK(events_named(run.trajectory, "impact").size() >= 5);
  }

  TEST_CASE("6. e > 0: bounce sequences accumulate and the capture policy ends each one") {
    // Fr 2: the wall is calm enough after landing for rebounds to decay (at Fr 3 with e = 0.5
    // the bouncing is sustained by the wall, as for a ball on a vibrating plate).
    auto prm = drum(0.03, 2.0);
    prm.restitution = 0.3;
    const DrumTablet model(prm);
    TightCvode backend;
    const auto run = run_tablet(model, backend, 0.0, 0.5);
    const auto captures = events_named(run.trajectory, "capture").size();
    const auto impacts = events_named(run.trajectory, "impact").size();
    CHECK(captures >= 1);
    CHECK(impacts > captures);
    CHECK(impacts < 60 * std::max<size_t>(captures, 1));  // rebounds decay geometrically
  }

  TEST_CASE("7. event phases after 1e5 cycles equal those of the first cycles to 1e-12 rad") {
    const DrumTablet model(drum(0.03, 3.0));
    const double T = model.period(), w = model.kinematics().omega();
    TightCvode a, b;
    hybrid::Simulator sa(model, a), sb(model, b);
    const auto early = sa.run(kRest, hybrid::Vec(), DrumTablet::rest_constants(0.0), {0, 0.0}, {20, 0.0});
    const auto late = sb.run(kRest, hybrid::Vec(), DrumTablet::rest_constants(0.0), {100000, 0.0}, {100020, 0.0});
    REQUIRE(early.events.size() == late.events.size());
    for (size_t i = 0; i < early.events.size(); ++i) {
      CHECK(late.events[i].t.cycles - early.events[i].t.cycles == 100000);
      CHECK(std::fabs(w * late.events[i].t.tau - w * early.events[i].t.tau) < 1e-12);
    }
    CHECK(late.events.back().t.seconds(T) > 1e5 * T);
  }

  TEST_CASE_TEMPLATE("8. large Fr (8, 20): multi-cycle flights land on the wall, far up", B, TightCvode, Analytic) {
    for (double Fr : {8.0, 20.0}) {
      const DrumTablet model(drum(0.03, Fr));
      B backend;
      const double T = model.period();
      const auto run = run_tablet(model, backend, 0.0, 0.5);
      const auto f = flights(run.trajectory, T);
      REQUIRE(!f.empty());
      double longest = 0;
      for (const auto& [tl, ti] : f) longest = std::max(longest, ti - tl);
      if (Fr == 20.0) CHECK(longest > T);
      for (const auto* e : events_named(run.trajectory, "impact")) {
        const double gap = model.flight_gap(e->x_before.data(), e->p_before);
        CHECK(std::fabs(gap) < 1e-12);
      }
      CHECK(run.psi_end > 0.3);
    }
  }

  TEST_CASE("9. a start high on the wall (psi 1.5 rad, mu 0.3) slips at t = 0 and slides back down") {
    const DrumTablet model(drum(0.03, 3.0, 0.3));
    TightCvode backend;
    const auto run = run_tablet(model, backend, 1.5, 0.2);
    const auto& ev = run.trajectory.events;
    REQUIRE(ev.size() >= 2);
    CHECK(ev[1].name == "slip");
    CHECK(ev[1].t.seconds(model.period()) == 0.0);
    CHECK(ev[1].mode_after == kSlide);
    CHECK(run.psi_end < 1.5);  // slides back down
  }

  TEST_CASE("9. at a start where N < 0 at once (psi 1.8 rad, Fr 3, mu 0.3) slip and lift-off are "
            "both due at t = 0: lift-off wins, the tablet leaves in flight without a slip") {
    // N(0) = R theta'(0)^2 (1 + sin psi) + g cos psi = 0.883 (1 + 0.974) - 9.81 * 0.227 < 0.
    const DrumTablet model(drum(0.03, 3.0, 0.3));
    const auto& k = model.kinematics();
    const double rate = k.eps() * k.omega();
    REQUIRE(0.1 * rate * rate * (1 + std::sin(1.8)) + 9.81 * std::cos(1.8) < 0);
    TightCvode backend;
    const auto run = run_tablet(model, backend, 1.8, 0.05);
    const auto& ev = run.trajectory.events;
    REQUIRE(ev.size() >= 2);
    CHECK(ev[1].t.seconds(model.period()) == 0.0);
    CHECK(ev[1].mode_after == kFlight);
    for (const auto& e : ev)
      if (e.t.seconds(model.period()) == 0.0) CHECK(e.name != "slip");
  }
}

namespace {

// Two guards that cross zero at the same instant t = 1: the first listed must win.
struct TwoGuards final : hybrid::HybridSystem {
  std::vector<hybrid::GuardSpec> specs{{"first", hybrid::Crossing::Falling}, {"second", hybrid::Crossing::Falling}};
  int mode_count() const override { return 1; }
  std::string mode_name(int) const override { return "only"; }
  int dimension(int) const override { return 0; }
  void vector_field(int, double, const double*, const hybrid::Vec&, double*) const override {}
  const std::vector<hybrid::GuardSpec>& guards(int, const hybrid::Vec&) const override { return specs; }
  void guard_values(int, double t, const double*, const hybrid::Vec&, double* g) const override {
    g[0] = 1 - t;
    g[1] = 2 * (1 - t);
  }
  void guard_rates(int, double, const double*, const hybrid::Vec&, double* dg) const override {
    dg[0] = -1;
    dg[1] = -2;
  }
  hybrid::Transition reset(int, int, double, const hybrid::Vec&, const hybrid::Vec&) const override { return {}; }
  bool has_guard_rates(int) const override { return true; }
  double max_step(int) const override { return 0.3; }
};

}  // namespace

TEST_CASE("simultaneous guards: the first listed wins") {
  TwoGuards sys;
  hybrid::BackendStats stats;
  hybrid::GuardWatch watch;
  const auto r = hybrid::locate_first_guard(watch, sys, 0, hybrid::Vec(), 0.0, 5.0, [](double, hybrid::Vec& x) { x.resize(0); },
                                            {}, [](double, const hybrid::Vec&) {}, stats);
  CHECK(r.guard == 0);
  CHECK_NEAR(r.t, 1.0, 0.0, 1e-15);  // the guards' common root, to round-off
}

TEST_CASE("event records hold up to kRecordCapacity constants inline and refuse a longer vector, naming the mode") {
  TwoGuards sys;
  hybrid::AnalyticBackend backend;
  hybrid::Simulator sim(sys, backend);
  hybrid::Vec p = hybrid::Vec::LinSpaced(hybrid::kRecordCapacity, 0.5, 7.5);
  const auto tr = sim.run(0, hybrid::Vec(), p, {0, 0.0}, {0, 2.0});
  REQUIRE(!tr.events.empty());
  CHECK(tr.events.front().p_before == p);  // kept exactly, all kRecordCapacity entries
  CHECK(tr.segments.front().p == p);
  p.conservativeResize(hybrid::kRecordCapacity + 1);
  p[hybrid::kRecordCapacity] = 8.5;
  bool named = false;
  try {
    sim.run(0, hybrid::Vec(), p, {0, 0.0}, {0, 2.0});
  } catch (const std::length_error& e) {
    named = std::string(e.what()).find("mode 'only'") != std::string::npos;
  }
  CHECK(named);
}

TEST_CASE("a start inside the lift-off window (N < 0) leaves at once in flight, not in the singular slide") {
  const DrumTablet model(drum(0.03, 5.0));
  TightCvode backend;
  hybrid::Simulator sim(model, backend);
  const double t0 = 0.5 * std::numbers::pi / model.kinematics().omega();  // omega t = pi/2
  REQUIRE(model.kinematics().normal_rest(t0, 0.0) < 0);
  const auto tr = sim.run(kRest, hybrid::Vec(), DrumTablet::rest_constants(0.0), {0, t0}, {0, t0 + model.period()});
  REQUIRE(tr.events.size() >= 3);
  CHECK(tr.events[1].name == "liftoff");
  CHECK(tr.events[1].mode_after == kFlight);
  CHECK(!tr.events[1].ambiguous);
  CHECK(tr.events[2].name == "impact");
}
