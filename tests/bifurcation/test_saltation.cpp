// The generic layer: the drum model's analytic Jacobians against the differenced defaults of
// HybridSystem, and the saltation-chained frozen-position maps (mu = inf and finite mu) against
// central differences of the fully simulated map, event type by event type.
#include <doctest/doctest.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/pd_boundary.hpp"
#include "hybrid/analytic_backend.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/simulator.hpp"
#include "hybrid/variational.hpp"
#include "tests/bifurcation/test_maps.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::bifurcation;
using vibrocoat::hybrid::HybridSystem;
using vibrocoat::hybrid::models::DrumTablet;
using vibrocoat::hybrid::models::DrumTabletParams;
using vibrocoat::hybrid::models::MuInfImpact;
namespace models = vibrocoat::hybrid::models;
using vibrocoat::bifurcation::testing::map_difference;

TEST_SUITE("bifurcation") {

// Proves: the drum's analytic field and guard Jacobians (rest, slide, flight) equal the generic
// central differences of HybridSystem (independent code: only vector_field/guard_values).
TEST_CASE("drum tablet: analytic vector-field and guard Jacobians agree with the differenced "
          "defaults") {
  DrumTabletParams p;
  p.mu = 0.4;
  p.Fr = 3.3;
  const DrumTablet model(p);
  const HybridSystem& base = model;
  const double T = model.period();
  int compared = 0;
  for (double t : {0.1 * T, 0.37 * T, 0.8 * T}) {
    for (double psi : {-0.4, 0.2, 1.1}) {
      for (double w : {-1.5, 0.3}) {
        Vec x(2), ps(2);
        x << psi, w;
        ps << (w < 0 ? -1.0 : 1.0), 0.0;
        const Mat J = model.vector_field_jacobian(models::kSlide, t, x, ps);
        const Mat Jd = base.HybridSystem::vector_field_jacobian(models::kSlide, t, x, ps);
        // Central differences with h = 1e-6 relative: error ~1e-10 of the entry's scale.
        for (int i = 0; i < J.rows(); ++i)
          for (int j = 0; j < J.cols(); ++j) {
            CHECK_NEAR(J(i, j), Jd(i, j), 1e-6, 1e-6 * (1 + Jd.cwiseAbs().maxCoeff()));
            ++compared;
          }
        for (int g = 0; g < 2; ++g) {
          const Vec dh = model.guard_gradient(models::kSlide, g, t, x, ps);
          const Vec dhd = base.HybridSystem::guard_gradient(models::kSlide, g, t, x, ps);
          for (int j = 0; j < dh.size(); ++j)
            CHECK_NEAR(dh[j], dhd[j], 1e-6, 1e-6 * (1 + dhd.cwiseAbs().maxCoeff()));
        }
      }
      const Vec pr = DrumTablet::rest_constants(psi);
      for (int g = 0; g < 3; ++g) {
        const Vec dh = model.guard_gradient(models::kRest, g, t, Vec(), pr);
        const Vec dhd = base.HybridSystem::guard_gradient(models::kRest, g, t, Vec(), pr);
        for (int j = 0; j < dh.size(); ++j)
          CHECK_NEAR(dh[j], dhd[j], 1e-6, 1e-6 * (1 + dhd.cwiseAbs().maxCoeff()));
      }
    }
  }
  // Flights launched from the wall, part-way to their impact.
  for (double psi : {-0.3, 0.4}) {
    for (double w : {0.0, 1.2}) {
      const vibrocoat::hybrid::Transition l = model.leave_wall(0.2 * T, psi, w, 0.05);
      Vec x;
      model.exact_flow(models::kFlight, 0.2 * T, l.x, l.p, 0.35 * T, x);
      const Vec dh = model.guard_gradient(models::kFlight, 0, 0.35 * T, x, l.p);
      const Vec dhd = base.HybridSystem::guard_gradient(models::kFlight, 0, 0.35 * T, x, l.p);
      for (int j = 0; j < dh.size(); ++j) {
        CAPTURE(j);
        CHECK_NEAR(dh[j], dhd[j], 1e-6, 1e-6 * (1 + dhd.cwiseAbs().maxCoeff()));
        ++compared;
      }
    }
  }
  CHECK(compared > 100);
}

// Proves: the mu = inf, stick frozen map, now a section plus projection over the saltation
// chain, still puts the period doublings where the hand-derived derivative put them (docs/bifurcation.md
// table, 10 digits, located to 1e-10 in Fr).
TEST_CASE("drum frozen map: mu = inf period doublings unchanged at Fr 4.0572660 / 4.2416074 / "
          "4.4387503 for a/R 0.02 / 0.03 / 0.04") {
  const MapFamily family = [](double a_over_r) {
    DrumTabletParams p;
    p.a_over_R = a_over_r;
    return std::unique_ptr<PoincareMap>(new DrumFrozenMap(p, DrumParameter::Fr));
  };
  ContinuationOptions o;
  o.lambda_min = 1.5;
  o.lambda_max = 8;
  const auto b = period_doubling_boundary(family, {0.02, 0.03, 0.04}, Vec::Constant(1, 0.5), 2.0,
                                          50, o);
  REQUIRE(b.size() == 3);
  const double ref[] = {4.0572660489, 4.2416074370, 4.4387502978};
  for (int i = 0; i < 3; ++i) {
    REQUIRE(b[i].found);
    // docs/bifurcation.md's values carry 10 decimals; the location bracket is 1e-10.
    CHECK_NEAR(b[i].lambda, ref[i], 0.0, 2e-9);
  }
}

// Proves: the finite-mu map's saltation-chained 2x2 Jacobian (admission, slide flows by the
// variational equations, lift-off, impact, relaunch, slip, stick, reverse) equals central
// differences of the fully simulated map; every event type is met on the way.
TEST_CASE("drum frozen map, finite mu: the saltation-chain Jacobian agrees with differences of "
          "the simulated map for every event type") {
  std::set<char> seen;
  int compared = 0;
  for (double mu : {0.2, 0.4, 0.9}) {
    DrumTabletParams p;
    p.mu = mu;
    DrumMapOptions tight;  // slides to 1e-12 so that the differences below resolve 1e-5
    tight.rtol = 1e-12;
    tight.atol = 1e-14;
    DrumFrozenMap map(p, DrumParameter::Fr, tight);
    for (double fr : {2.5, 3.5, 5.0}) {
      for (double phase : {0.3, 0.9, 2.0}) {
        for (double u : {0.0, -2.0, 0.7, 3.0}) {
          Vec x(2);
          x << phase, u;
          MapRequest jac;
          jac.jacobian = true;
          MapStep s;
          try {
            s = map.step(x, fr, jac);
          } catch (const MapError&) {
            continue;
          }
          for (int j = 0; j < (u == 0 ? 1 : 2); ++j) {
            const double h = j == 0 ? 1e-5 : 1e-5 * std::max(1.0, std::abs(u));
            Vec col;
            if (!map_difference(map, x, fr, j, h, s.signature, col)) continue;
            CAPTURE(mu);
            CAPTURE(fr);
            CAPTURE(phase);
            CAPTURE(u);
            CAPTURE(s.signature);
            // Differences of a map computed to rtol 1e-12 with h = 1e-5: tolerance noise / h
            // ~1e-7 and truncation h^2 ~1e-9 of the column's scale; 1e-5 leaves a margin and is
            // far below any error of a missing or wrong saltation term (O(1)).
            const double scale = 1 + col.cwiseAbs().maxCoeff();
            for (int i = 0; i < 2; ++i) CHECK_NEAR(s.jacobian(i, j), col[i], 0.0, 1e-5 * scale);
            ++compared;
            for (char c : s.signature) seen.insert(c);
          }
        }
      }
    }
  }
  CHECK(compared > 40);
  for (char c : std::string("ILRPS")) {
    CAPTURE(c);
    CHECK(seen.count(c) == 1);
  }
}

// Proves: as mu grows the finite-mu map tends to the mu = inf `limit` rule's map (MODEL.md:
// `limit` is infinitely strong friction acting after an impact that keeps v_t).
TEST_CASE("drum frozen map: mu -> large converges to the limit rule's map") {
  DrumTabletParams lim;
  lim.mu_inf_impact = MuInfImpact::Limit;
  DrumFrozenMap limit_map(lim, DrumParameter::Fr);
  int compared = 0;
  for (double phase : {0.4, 1.0}) {
    Vec x(2);
    x << phase, 0.0;
    const double fr = 3.0;
    MapStep ref;
    try {
      ref = limit_map.step(x, fr, {});
    } catch (const MapError&) {
      continue;
    }
    double previous = 1e300;
    for (double mu : {1e2, 1e3, 1e4}) {
      DrumTabletParams p;
      p.mu = mu;
      DrumFrozenMap map(p, DrumParameter::Fr);
      const MapStep s = map.step(x, fr, {});
      const double d = angle_difference(map, s.x, ref.x).cwiseAbs().maxCoeff();
      CAPTURE(mu);
      CHECK(d < previous);
      previous = d;
    }
    // A slide at speed u stops within R u / (mu g): the phase error is O(1/mu).
    CHECK(previous < 1e-3);
    ++compared;
  }
  CHECK(compared == 2);
}

// Proves: the saltation matrix of each single event of the drum model (lift-off, slip, stick,
// reverse, impact with e = 0 and e = 0.5, relaunch, capture), joined to the flow Jacobians on
// either side (hybrid/variational), equals central differences of the simulated flow across
// that one event, from inside the segment before it to inside the one after it.
TEST_CASE("drum tablet: the saltation matrix of every single event type agrees with differences "
          "of the simulated flow across that event") {
  using namespace vibrocoat::hybrid;
  CvodeOptions tight;  // slides to 1e-12 so that differences with h = 1e-5 resolve 1e-6
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  AnalyticBackend backend(tight);
  std::map<std::string, int> checked;
  int truncation_checked = 0;
  struct Start {
    double phase, u, psi;
  };
  std::vector<Start> starts;
  for (double phase : {0.3, 0.9, 2.0})
    for (double u : {0.0, -2.0, 0.7, 0.2})
      for (double psi : {0.0, 0.3, 0.35}) starts.push_back({phase, u, psi});
  for (const auto& row : {std::pair{0.2, 0.0}, {0.2, 0.5}, {0.9, 0.0}, {0.9, 0.5}}) {
    const double mu = row.first, e = row.second;  // not bound: clang 14 cannot capture bindings (CAPTURE)
    DrumTabletParams p;
    p.mu = mu;
    p.restitution = e;
    p.capture_speed = 0.05;  // a capture within a few rebounds
    for (double fr : {2.5, 3.5, 5.0}) {
      p.Fr = fr;
      const DrumTablet m(p);
      const double Tm = m.period();
      Simulator run(m, backend);
      for (const auto& s0 : starts) {
        const double phase = s0.phase, u = s0.u, psi = s0.psi;  // not bound: clang 14 cannot capture bindings
        Vec x0(2), p0(2);
        x0 << psi, u;
        p0 << (u < 0 ? -1.0 : 1.0), 0.0;
        const TimePoint start{0, phase / (2 * std::numbers::pi) * Tm};
        const int mode0 = u == 0 ? models::kRest : models::kSlide;
        const Vec xs = u == 0 ? Vec() : x0, ps = u == 0 ? DrumTablet::rest_constants(psi) : p0;
        Trajectory tr;
        try {
          tr = run.run(mode0, xs, ps, start, TimePoint{3, start.tau});
        } catch (const NumericalError&) {
          continue;
        }
        const auto& ev = tr.events;
        for (std::size_t i = 1; i + 1 < ev.size(); ++i) {
          // One reset (its chain i..j), a segment a..i before it, a segment j..b after it.
          if (ev[i].guard < 0 || ev[i].continues || ev[i].ambiguous) continue;
          std::size_t j = i;
          std::string key = ev[i].name;
          while (j + 1 < ev.size() && ev[j + 1].continues) key += "+" + ev[++j].name;
          const std::string tally = key + (e > 0 ? " (e > 0)" : "");
          if (j + 1 >= ev.size() || checked[tally] >= 2) continue;
          const EventRecord& a = ev[i - 1];
          const EventRecord& b = ev[j + 1];
          // (the segment before starts at a guard event, or at the start if nothing was
          // admitted)
          if (ev[i - 1].continues || (a.guard < 0 && a.name != "start") ||
              a.mode_after != ev[i].mode_before)
            continue;
          const double ta = a.t.seconds(Tm), te = ev[i].t.seconds(Tm), tb = b.t.seconds(Tm);
          if (te - ta < 1e-3 * Tm || tb - te < 1e-3 * Tm) continue;
          const int m0 = ev[i].mode_before, m1 = ev[j].mode_after;
          // Start 30% into the segment before, stop halfway into the one after.
          const double t0 = ta + 0.3 * (te - ta), t1 = te + 0.5 * (tb - te);
          Vec xa = a.x_after;
          if (xa.size() > 0)
            xa = backend.advance(m, m0, a.t.tau, a.x_after, a.p_after,
                                 a.t.tau + (t0 - ta), SampleGrid{}, {}).x;
          const double tau0 = a.t.tau + (t0 - ta), taue = ev[i].t.tau;
          // The chain: flow before, the event's saltation, flow after.
          const Mat before = flow_jacobian(m, m0, tau0, xa, a.p_after, te - t0);
          const EventJacobian ej =
              event_jacobian(m, m0, ev[i].guard, taue, ev[i].x_before, ev[i].p_before, m1,
                             ev[j].x_after, ev[j].p_after);
          const Mat after = flow_jacobian(m, m1, taue, ev[j].x_after, ev[j].p_after, t1 - te);
          const Mat chain = after * ej.saltation * before;
          // The simulated flow from (t0 + dt, x0 + dx) to t1 + dt, through that one reset, by
          // central differences with relative step h (nullopt if a perturbed run meets another
          // event sequence).
          const int n0 = static_cast<int>(xa.size());
          auto simulated = [&](double h) -> std::optional<Mat> {
            Mat diff(chain.rows(), 1 + n0);
            for (int c = 0; c <= n0; ++c) {
              const double step = c == 0 ? h * Tm : h * std::max(1.0, std::abs(xa[c - 1]));
              Vec y[2];
              for (int sgn = 0; sgn < 2; ++sgn) {
                const double k = sgn == 0 ? 1.0 : -1.0;
                Vec xx = xa;
                double tt0 = tau0, tt1 = tau0 + (t1 - t0);
                if (c == 0) {
                  tt0 += k * step;
                  tt1 += k * step;
                } else {
                  xx[c - 1] += k * step;
                }
                Trajectory r;
                try {
                  r = run.run(m0, xx, a.p_after, TimePoint{0, tt0}.rebased(Tm),
                              TimePoint{0, tt1}.rebased(Tm));
                } catch (const NumericalError&) {
                  return std::nullopt;
                }
                std::string got;
                for (const auto& re : r.events)
                  if (re.name != "start" && re.name != "end")
                    got += (got.empty() ? "" : "+") + re.name;
                if (got != key || r.final_mode != m1) return std::nullopt;
                y[sgn] = extended_state(tt1, r.final_x, r.final_p);
              }
              diff.col(c) = (y[0] - y[1]) / (2 * step);
            }
            return diff;
          };
          // The largest mismatch of the chain against differences, per column's scale.
          auto mismatch = [&](const Mat& diff) {
            double worst = 0;
            for (int c = 0; c <= n0; ++c) {
              const double scale = 1 + diff.col(c).cwiseAbs().maxCoeff();
              for (int r = 1; r < chain.rows(); ++r)
                worst = std::max(worst, std::abs(chain(r, c) - diff(r, c)) / scale);
            }
            return worst;
          };
          // The step: an impact at normal speed vn has an event time with derivatives
          // d^k t / dx^k ~ (v0 / vn)^(2k - 1), so the differences' relative truncation error
          // grows as (h (v0 / vn)^2)^2 (v0 = a omega, the wall's speed): h = 1e-5 (vn / v0)^2,
          // at least 1e-7 (the runs' noise 1e-12 / h stays below 1e-5). Captured impacts are
          // the slow ones (vn < capture_speed / e), where 1e-5 errs by up to 2e-2.
          double h = 1e-5;
          const bool impact = key.find("impact") != std::string::npos;
          if (impact) {
            const auto v = m.relative_velocity(m0, taue, ev[i].x_before, ev[i].p_before);
            const double at = m.position(m0, taue, ev[i].x_before, ev[i].p_before).psi;
            const double vn = -v.x * std::sin(at) + v.y * std::cos(at);
            const double v0 = p.a_over_R * p.R * 2 * std::numbers::pi / Tm;
            h = std::clamp(1e-5 * (vn / v0) * (vn / v0), 1e-7, 1e-5);
          }
          const auto diff_h = simulated(h);
          if (!diff_h) continue;
          const Mat& diff = *diff_h;
          CAPTURE(key);
          CAPTURE(e);
          CAPTURE(fr);
          CAPTURE(phase);
          CAPTURE(u);
          CAPTURE(h);
          // Differences with relative step h of runs to rtol 1e-12: round-off and solver
          // noise ~1e-12 / h <= 1e-5, truncation (above) ~1e-10, of each column's scale; the
          // Jacobians' own differences (relative step 2e-4, fourth order) err ~1e-13. A wrong
          // or missing saltation term is O(1) of the column.
          CHECK(mismatch(diff) <= 2e-5);
          // Where the fixed step 1e-5 misses by more than 1e-4, that is truncation (it falls
          // as h^2: by ~100 at 1e-6), not a wrong saltation (an h-independent error).
          if (h < 1e-5) {
            const auto d5 = simulated(1e-5), d6 = simulated(1e-6);
            if (d5 && d6 && mismatch(*d5) > 1e-4) {
              CHECK(mismatch(*d6) < mismatch(*d5) / 30);
              ++truncation_checked;
            }
          }
          ++checked[tally];
        }
      }
    }
  }
  std::string seen;
  for (const auto& [k, n] : checked) seen += k + "; ";
  CAPTURE(seen);
  CHECK(truncation_checked >= 1);
  for (const char* name : {"liftoff", "slip", "stick", "reverse", "impact", "relaunch",
                           "capture"}) {
    bool found = false;
    for (const auto& [k, n] : checked) found = found || k.find(name) != std::string::npos;
    CAPTURE(name);
    CHECK(found);
  }
}

}  // TEST_SUITE
