// The drum's sign-keeping spans (guard_values_rates_spans), which let the event layer skip
// samples and dip tests: each claim is checked against the guard itself sampled densely on the
// exact flow (an independent check: the guard's own formula, no bound), on states far wider than
// the reference scenes (a/R up to 0.05, Fr up to 8, finite and infinite mu, rebounds).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "hybrid/event_isolation.hpp"
#include "tests/hybrid/dip_system.hpp"
#include "tests/hybrid/drum_helpers.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat;
using namespace vibrocoat::test;
using hybrid::Vec;
using hybrid::models::kFlight;
using hybrid::models::kRest;

namespace {

constexpr int kDense = 400;  // guard samples inside each claimed span

// Largest span claimed over the states; fails the test case at the first guard that changes
// sign inside its span, or that is not monotone inside its monotone stretch (for a flight the
// gap, of which the guard is a positive multiple).
struct SpanCheck {
  double longest = 0;       // longest span claimed (s)
  long claims = 0;          // spans > 0 checked
  long monotone_claims = 0;  // monotone stretches > 0 checked
};

// The state of the mode at any time of the check (an empty one at rest).
using StateAt = std::function<void(double s, Vec& x)>;

SpanCheck check_spans(const DrumTablet& model, int mode, const Vec& p, double t0,
                      double duration, int points, const StateAt& state_at) {
  SpanCheck out;
  const int n = static_cast<int>(model.guards(mode, p).size());
  std::vector<double> level(n, 0.0), g(n), dg(n), span(n), monotone(n), gs(n);
  Vec x, xs;
  // The guard i (a flight's gap, of which the guard is a positive multiple) at time s.
  auto value_at = [&](int i, double s) {
    state_at(s, xs);
    model.guard_values(mode, s, xs.data(), p, gs.data());
    return mode == kFlight ? model.flight_gap(xs.data(), p) : gs[i];
  };
  for (int k = 0; k < points; ++k) {
    const double t = t0 + duration * k / points;
    state_at(t, x);
    model.guard_values_rates_spans(mode, t, x.data(), p, level.data(), g.data(), dg.data(),
                                   span.data(), monotone.data());
    for (int i = 0; i < n; ++i) {
      if (!(monotone[i] > 0)) continue;
      ++out.monotone_claims;
      // An unbounded claim (a constant rate) is checked over two periods.
      const double m = std::min(monotone[i], 2 * model.period());
      double before = value_at(i, t), direction = 0;
      for (int j = 1; j <= kDense; ++j) {
        const double now = value_at(i, t + m * j / (kDense + 1.0)), step = now - before;
        // Round-off of the guard's formula (~1e-15 of its size) can flip a flat step's sign.
        if (std::fabs(step) > 1e-12 * std::max(std::fabs(now), std::fabs(before))) {
          if (direction != 0 && std::signbit(step) != std::signbit(direction)) {
            CAPTURE(mode);
            CAPTURE(i);
            CAPTURE(t);
            CAPTURE(monotone[i]);
            FAIL_CHECK("guard turned inside its claimed monotone stretch");
            return out;
          }
          direction = step;
        }
        before = now;
      }
    }
    for (int i = 0; i < n; ++i) {
      if (!(span[i] > 0)) continue;
      ++out.claims;
      out.longest = std::max(out.longest, span[i]);
      const double then = value_at(i, t);
      for (int j = 1; j <= kDense; ++j) {
        const double s = t + span[i] * j / (kDense + 1.0), now = value_at(i, s);
        if (std::signbit(now) != std::signbit(then) || now == 0) {
          CAPTURE(mode);
          CAPTURE(i);
          CAPTURE(t);
          CAPTURE(span[i]);
          CAPTURE(s);
          FAIL_CHECK("guard changed sign inside its claimed span");
          return out;
        }
      }
    }
  }
  return out;
}

// A slide integrated by classical RK4 on the model's vector field with step T / 32000 (its error
// ~1e-14 of the state is far below the guard's distance from zero wherever a span is claimed,
// since a span needs |guard| > 0 at its start), stored, and read at any time by one partial step
// from the stored state before it.
class Rk4Slide {
 public:
  Rk4Slide(const DrumTablet& model, const Vec& p, double t0, const Vec& x0, double duration)
      : model_(model), p_(p), t0_(t0), h_(model.period() / 32000) {
    states_.push_back(x0);
    for (double t = t0; t < t0 + duration; t += h_) states_.push_back(step(t, states_.back(), h_));
  }
  void operator()(double s, Vec& x) const {
    const auto k = std::min(static_cast<std::size_t>((s - t0_) / h_), states_.size() - 1);
    const double tk = t0_ + static_cast<double>(k) * h_;
    x = step(tk, states_[k], s - tk);
  }

 private:
  Vec step(double t, const Vec& x, double h) const {
    double k[4][2], y[2];
    const double c[4] = {0, 0.5, 0.5, 1};
    for (int j = 0; j < 4; ++j) {
      for (int d = 0; d < 2; ++d) y[d] = x[d] + (j ? c[j] * h * k[j - 1][d] : 0.0);
      model_.vector_field(hybrid::models::kSlide, t + c[j] * h, y, p_, k[j]);
    }
    Vec out(2);
    for (int d = 0; d < 2; ++d) out[d] = x[d] + h / 6 * (k[0][d] + 2 * k[1][d] + 2 * k[2][d] + k[3][d]);
    return out;
  }
  const DrumTablet& model_;
  Vec p_;
  double t0_, h_;
  std::vector<Vec> states_;
};

// The dip sampled every 0.1 on its exact flow x = t; with spans on, the exact bound |g''| = 2 lets
// the watch skip ahead toward the dip.
hybrid::SegmentResult first_dip(const DipSystem& sys, hybrid::BackendStats& stats) {
  hybrid::GuardWatch watch;
  return hybrid::locate_first_guard(watch, sys, 0, Vec::Zero(1), 0.0, 5.0,
                                    [](double t, Vec& x) { x.resize(1); x[0] = t; }, {},
                                    [](double, const Vec&) {}, stats);
}

}  // namespace

TEST_SUITE("hybrid.guard_spans") {
  TEST_CASE("with spans the watch still finds a dip narrower than its sample step, at the same "
            "root, with no more guard evaluations than without (the spans both skip samples and "
            "certify the root as the interval's first)") {
    hybrid::BackendStats with, without;
    const auto a = first_dip(DipSystem(true, true, 0.1), with);
    const auto b = first_dip(DipSystem(true, false, 0.1), without);
    REQUIRE(a.guard == 0);
    REQUIRE(b.guard == 0);
    // The root 1 - d to a few ulps (the refinement's bracket).
    CHECK_NEAR(a.t, 1 - DipSystem::kHalfWidth, 0.0, 1e-15);
    CHECK_NEAR(b.t, 1 - DipSystem::kHalfWidth, 0.0, 1e-15);
    CHECK(with.guard_evals <= without.guard_evals);
  }

  TEST_CASE("with spans the watch reports the first of three crossings inside one sample "
            "interval (cos t + 1/2 falls at 2 pi / 3, rises at 4 pi / 3, falls at 8 pi / 3, the "
            "samples at 0 and 9 see one sign change)") {
    hybrid::BackendStats stats;
    hybrid::GuardWatch watch;
    const TripleCrossingSystem sys;
    const auto hit = hybrid::locate_first_guard(
        watch, sys, 0, Vec::Zero(1), 0.0, 20.0, [](double t, Vec& x) { x.resize(1); x[0] = t; },
        {}, [](double, const Vec&) {}, stats);
    REQUIRE(hit.guard == 0);
    // The root 2 pi / 3 to a few ulps (the refinement's bracket), not 8 pi / 3.
    CHECK_NEAR(hit.t, 2 * std::numbers::pi / 3, 0.0, 1e-14);
  }

  TEST_CASE("rest spans: N and mu N -+ F keep their sign over every claimed span and are "
            "monotone over every claimed monotone stretch (random wall points and phases, a/R "
            "0.01-0.05, Fr 1-8, mu inf and 0.2-0.9)") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    long claims = 0, monotone_claims = 0;
    for (int trial = 0; trial < 60; ++trial) {
      const double aR = 0.01 + 0.04 * u(rng), Fr = 1 + 7 * u(rng);
      const double mu = trial % 3 == 0 ? INFINITY : 0.2 + 0.7 * u(rng);
      const DrumTablet model(drum(aR, Fr, mu));
      const double psi = -std::numbers::pi / 2 + 1.5 * std::numbers::pi * u(rng);
      const SpanCheck c = check_spans(model, kRest, DrumTablet::rest_constants(psi),
                                      model.period() * u(rng), model.period(), 16,
                                      [](double, Vec& x) { x.resize(0); });
      claims += c.claims;
      monotone_claims += c.monotone_claims;
    }
    CHECK(claims > 500);  // the check saw spans (a model claiming none would pass vacuously)
    CHECK(monotone_claims > 500);
  }

  TEST_CASE("slide spans: N_slide and s w (s F_rest on the frictionless slide) keep their sign "
            "over every claimed span and are monotone over every claimed monotone stretch "
            "(random slides, a/R 0.01-0.05, Fr 1-8, mu 0.2-0.9 and the mu = inf free slide)") {
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    long claims = 0, monotone_claims = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const double aR = 0.01 + 0.04 * u(rng), Fr = 1 + 7 * u(rng);
      const bool free = trial % 4 == 0;
      const DrumTablet model(drum(aR, Fr, free ? INFINITY : 0.2 + 0.7 * u(rng)));
      const double scale = std::sqrt(model.params().g / model.params().R);  // 1/s
      const double psi = -0.8 + 1.6 * u(rng), w = (u(rng) - 0.5) * 2 * scale;
      const Vec p = hybrid::models::SlideConstants{w >= 0 ? 1.0 : -1.0, free}.vec();
      const double t0 = model.period() * u(rng);
      // Claims reach one sample step (T / 16) past the last of the 8 points.
      const Rk4Slide slide(model, p, t0, (Vec(2) << psi, w).finished(), 1.1 * model.period());
      const SpanCheck c = check_spans(model, hybrid::models::kSlide, p, t0, model.period(), 8,
                                      std::cref(slide));
      claims += c.claims;
      monotone_claims += c.monotone_claims;
    }
    CHECK(claims > 200);  // the check saw spans (a model claiming none would pass vacuously)
    CHECK(monotone_claims > 100);
  }

  TEST_CASE("flight spans: the gap keeps its sign over every claimed span and is monotone over "
            "every claimed monotone stretch (random launches: lift-offs at zero speed and "
            "rebounds with tangential and normal speed)") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    long claims = 0, monotone_claims = 0;
    double longest_over_T = 0;
    for (int trial = 0; trial < 60; ++trial) {
      const double aR = 0.01 + 0.04 * u(rng), Fr = 1.5 + 6.5 * u(rng);
      const DrumTablet model(drum(aR, Fr));
      const double T = model.period(), t = T * u(rng), psi = -0.5 + 1.5 * u(rng);
      const double scale = std::sqrt(model.params().g * model.params().R);  // m/s
      const double w = trial % 2 ? 0.0 : (u(rng) - 0.5) * scale / model.params().R;
      const double vn = trial % 2 ? 0.0 : 0.3 * scale * u(rng);
      const hybrid::Transition tr = model.leave_wall(t, psi, w, vn);
      const SpanCheck c = check_spans(model, kFlight, tr.p, t, 2 * T, 40, [&](double s, Vec& x) {
        model.exact_flow(kFlight, t, tr.x, tr.p, s, x);
      });
      claims += c.claims;
      monotone_claims += c.monotone_claims;
      longest_over_T = std::max(longest_over_T, c.longest / T);
    }
    CHECK(claims > 500);
    CHECK(monotone_claims > 500);
    CHECK(longest_over_T > 1.0 / 16);  // spans beyond the fixed sample step exist
  }
}
