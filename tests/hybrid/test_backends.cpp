// The odeint and euler backends against the analytic reference (issue 3): event sequences,
// event times, and convergence at each method's expected order.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/near.hpp"
#include "hybrid/euler/euler_backend.hpp"
#include "hybrid/models/work_precision.hpp"
#include "hybrid/odeint/odeint_backend.hpp"
#include "hybrid/simulator.hpp"
#include "tests/hybrid/backends.hpp"
#include "tests/hybrid/dip_system.hpp"

using namespace vibrocoat;
using hybrid::models::DrumTablet;
using hybrid::models::run_tablet;
using hybrid::models::TabletRun;
namespace wp = hybrid::models;

namespace {

constexpr double kTEnd = 0.5;

struct TightOdeint : hybrid::OdeintBackend {
  TightOdeint() : hybrid::OdeintBackend(hybrid::OdeintOptions{1e-12, 1e-14}) {}
};
struct FineEuler : hybrid::EulerBackend {
  FineEuler() : hybrid::EulerBackend(hybrid::EulerOptions{1e-6}) {}
};

TabletRun reference_run(const DrumTablet& model) {
  auto backend = wp::make_study_backend(wp::reference_config());
  return run_tablet(model, *backend, 0.0, kTEnd);
}

TabletRun run_with(const DrumTablet& model, const wp::WpConfig& config) {
  auto backend = wp::make_study_backend(config);
  return run_tablet(model, *backend, 0.0, kTEnd);
}

// Least-squares slope of log(y) against log(x).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// A toy system for the event rules: x' = 1 from x(0) = 0 (so x = t), with guards given in t.
class Clock final : public test::UnitClockSystem {
 public:
  explicit Clock(std::vector<hybrid::GuardSpec> specs, double (*g)(int, double))
      : UnitClockSystem(std::move(specs)), g_(g) {}
  std::string mode_name(int) const override { return "clock"; }
  void guard_values(int, double, const double* x, const hybrid::Vec&, double* g) const override {
    for (size_t i = 0; i < specs_.size(); ++i) g[i] = g_(static_cast<int>(i), x[0]);
  }
  hybrid::Transition reset(int, int guard, double, const hybrid::Vec& x,
                           const hybrid::Vec& p) const override {
    return {{{specs_[guard].name, 0, false}}, 0, x, p, true};
  }
  double max_step(int) const override { return 0.25; }

 private:
  double (*g_)(int, double);
};

hybrid::Trajectory run_clock(const Clock& sys, hybrid::Backend& backend) {
  hybrid::Simulator sim(sys, backend);
  return sim.run(0, hybrid::Vec::Zero(1), hybrid::Vec(), {0, 0.0}, {0, 5.0});
}

}  // namespace

TEST_SUITE("hybrid.backends") {
  TEST_CASE_TEMPLATE("every backend gives the analytic event sequence (names and order) on every "
                     "reference scene at tight tolerance (euler at dt = 1e-6 s)",
                     B, test::TightCvode, test::TightCvodeBdf, TightOdeint, FineEuler) {
    for (const auto& scene : wp::reference_scenes()) {
      CAPTURE(scene.name);
      const DrumTablet model(scene.params);
      const TabletRun ref = reference_run(model);
      B backend;
      const TabletRun run = run_tablet(model, backend, 0.0, kTEnd);
      REQUIRE(ref.trajectory.events.size() > 10);
      CHECK(wp::event_names(run) == wp::event_names(ref));
    }
  }

  TEST_CASE("odeint (default rtol 1e-10, atol 1e-12) puts every event within 1e-9 s of the "
            "analytic backend's on every reference scene, and the final psi within 1e-9 rad") {
    for (const auto& scene : wp::reference_scenes()) {
      CAPTURE(scene.name);
      const DrumTablet model(scene.params);
      const TabletRun ref = reference_run(model);
      hybrid::OdeintBackend backend;
      const auto e = wp::compare_runs(ref, run_tablet(model, backend, 0.0, kTEnd), model.period());
      REQUIRE(e.same_sequence);
      CHECK(e.event_time < 1e-9);
      CHECK(e.psi < 1e-9);
    }
  }

  TEST_CASE("the analytic reference agrees with odeint at rtol 1e-12 (an independent method) to "
            "1e-10 rad in the final psi on every reference scene") {
    for (const auto& scene : wp::reference_scenes()) {
      CAPTURE(scene.name);
      const DrumTablet model(scene.params);
      const auto e = wp::compare_runs(reference_run(model),
                                      run_with(model, {wp::WpMethod::Odeint, 1e-12}),
                                      model.period());
      REQUIRE(e.same_sequence);
      CHECK(e.psi < 1e-10);
      CHECK(e.event_time < 1e-11);
    }
  }

  TEST_CASE("euler converges at first order in dt, impact detection included: log error against "
            "log dt (dt = 1e-4 ... 3e-6 s) has slope 1 +- 0.25 in event times and final psi") {
    const std::vector<double> dts{1e-4, 3e-5, 1e-5, 3e-6};
    // The slide counts and cancellations below were measured with the article's kept rule.
    for (const auto& scene : wp::reference_scenes(wp::ImpactFriction::Kept)) {
      CAPTURE(scene.name);
      const DrumTablet model(scene.params);
      const TabletRun ref = reference_run(model);
      std::vector<double> err_t, err_psi;
      for (double dt : dts) {
        const auto e = wp::compare_runs(ref, run_with(model, {wp::WpMethod::Euler, dt}),
                                        model.period());
        REQUIRE(e.same_sequence);
        // Each step-end event is late by less than one step; earlier delays shift later events,
        // so over 0.5 s the error is a modest multiple of dt.
        CHECK(e.event_time < 20 * dt);
        err_t.push_back(e.event_time);
        err_psi.push_back(e.psi);
      }
      const double slope_t = log_log_slope(dts, err_t), slope_psi = log_log_slope(dts, err_psi);
      CAPTURE(slope_t);
      CAPTURE(slope_psi);
      // First order: slope 1; +- 0.25 absorbs the event-grid noise of a 4-point fit.
      CHECK_NEAR(slope_t, 1.0, 0.0, 0.25);
      if (scene.name != "aR0.03_Fr3_mu0.4") {
        CHECK_NEAR(slope_psi, 1.0, 0.0, 0.25);
        continue;
      }
      // There the final psi sums the signed errors of eight slides, and they nearly cancel at
      // dt = 3e-5 s (2e-5 rad, below the 4e-5 at 1e-5 s), so a fit is meaningless; first order
      // still bounds every point: error <= 2 (dt / 1e-4 s) err(1e-4 s).
      for (size_t k = 1; k < dts.size(); ++k) {
        CAPTURE(dts[k]);
        CHECK(err_psi[k] <= 2 * err_psi[0] * dts[k] / dts[0]);
      }
    }
  }

  TEST_CASE("cvode (Adams and BDF) error in the final psi is proportional to rtol on the sliding "
            "scene: log-log slope 1 +- 0.4 over rtol 1e-5 ... 1e-10, and below 1e-8 rad at 1e-10") {
    const auto scene = wp::reference_scenes().back();  // a/R 0.02, Fr 2, mu 0.4: slides
    REQUIRE(std::isfinite(scene.params.mu));
    const DrumTablet model(scene.params);
    const TabletRun ref = reference_run(model);
    const std::vector<double> rtols{1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
    for (auto method : {wp::WpMethod::CvodeAdams, wp::WpMethod::CvodeBdf}) {
      CAPTURE(wp::method_label(method));
      std::vector<double> err;
      for (double rtol : rtols) {
        const auto e = wp::compare_runs(ref, run_with(model, {method, rtol}), model.period());
        REQUIRE(e.same_sequence);
        err.push_back(std::max(e.psi, 1e-15));
      }
      const double slope = log_log_slope(rtols, err);
      CAPTURE(slope);
      // Error proportional to rtol: slope 1; CVODE's step-size heuristics make it +- 0.4.
      CHECK_NEAR(slope, 1.0, 0.0, 0.4);
      CHECK(err.back() < 1e-8);
    }
  }

  TEST_CASE("odeint error in the final psi falls with rtol on the sliding scene: 100 times "
            "smaller at rtol 1e-11 than at 1e-4, < 3e-10 rad at 1e-10, < 1e-10 rad at 1e-11") {
    const auto scene = wp::reference_scenes().back();
    const DrumTablet model(scene.params);
    const TabletRun ref = reference_run(model);
    auto err_at = [&](double rtol) {
      const auto e = wp::compare_runs(ref, run_with(model, {wp::WpMethod::Odeint, rtol}),
                                      model.period());
      REQUIRE(e.same_sequence);
      return e.psi;
    };
    const double e4 = err_at(1e-4), e10 = err_at(1e-10), e11 = err_at(1e-11);
    // At loose rtol the model's step cap (max_step), not the tolerance, bounds the error.
    CHECK(e4 < 1e-4);
    CHECK(e10 < 3e-10);
    CHECK(e11 < 1e-10);
    CHECK(e11 < e4 / 100);
  }

  TEST_CASE("on the mu = inf scenes (flights and rests only) cvode and odeint are exact to 1e-12 "
            "rad at every rtol from 1e-3: the free-fall-frame flight is integrated exactly") {
    for (const auto& scene : wp::reference_scenes()) {
      if (std::isfinite(scene.params.mu)) continue;
      CAPTURE(scene.name);
      const DrumTablet model(scene.params);
      const TabletRun ref = reference_run(model);
      for (auto method : {wp::WpMethod::CvodeAdams, wp::WpMethod::Odeint}) {
        for (double rtol : {1e-3, 1e-6}) {
          const auto e = wp::compare_runs(ref, run_with(model, {method, rtol}), model.period());
          REQUIRE(e.same_sequence);
          CHECK(e.psi < 1e-12);
        }
      }
    }
  }

  TEST_CASE("odeint: of two guards crossing at the same instant the one listed first fires") {
    const Clock sys({{"second_listed_first", hybrid::Crossing::Falling},
                     {"first", hybrid::Crossing::Falling}},
                    [](int, double t) { return 1.3 - t; });
    hybrid::OdeintBackend backend;
    const auto tr = run_clock(sys, backend);
    REQUIRE(tr.events.size() >= 2);
    CHECK(tr.events[1].name == "second_listed_first");
    // The root is located to round-off of t ~ 1: a few ulps.
    CHECK_NEAR(tr.events[1].t.seconds(0), 1.3, 0.0, 1e-15);
  }

  TEST_CASE("odeint: a guard starting at zero is armed once it leaves zero, then fires at its "
            "next crossing in its direction, a crossing in the other direction does not fire") {
    // g = t (t - 1)(t - 2): 0 at the start, positive on (0, 1), falls through 0 at t = 1 (not
    // its direction) and rises through 0 at t = 2.
    const Clock rising({{"rise", hybrid::Crossing::Rising}},
                       [](int, double t) { return t * (t - 1) * (t - 2); });
    hybrid::OdeintBackend backend;
    const auto tr = run_clock(rising, backend);
    REQUIRE(tr.events.size() >= 2);
    CHECK(tr.events[1].name == "rise");
    CHECK(std::fabs(tr.events[1].t.seconds(0) - 2.0) < 1e-14);
  }

  TEST_CASE("odeint: a guard that only touches zero (an extremum at 0 between steps) does not fire") {
    const Clock touch({{"touch", hybrid::Crossing::Falling}},
                      [](int, double t) { return (t - 1.1) * (t - 1.1); });
    hybrid::OdeintBackend backend;
    const auto tr = run_clock(touch, backend);
    CHECK(tr.events.back().name == "end");
    CHECK(tr.events.size() == 2);
  }

  TEST_CASE_TEMPLATE("cvode and odeint find a guard that dips below zero and back within one "
                     "step and one sample (the dip test on the dense output), without guard rates "
                     "the dip is not seen",
                     B, test::TightCvode, TightOdeint) {
    B backend;
    const test::DipSystem dip(true, false, 2.0);  // sampled every 2 s, far longer than the dip
    hybrid::Simulator sim(dip, backend);
    const auto tr = sim.run(0, hybrid::Vec::Zero(1), hybrid::Vec(), {0, 0.0}, {0, 5.0});
    REQUIRE(tr.events.size() >= 2);
    CHECK(tr.events[1].name == "dip");
    // Root 1 - d of x = t, located to a few ulps on an exact dense output (x is linear).
    CHECK_NEAR(tr.events[1].t.seconds(0), 1 - test::DipSystem::kHalfWidth, 0.0, 1e-14);
    // The steps were long: fewer than 40 over ~1 s, so the 2e-3 s dip lay inside one of them.
    CHECK(backend.stats().steps < 40);
    B blind;
    const test::DipSystem no_rates(false, false, 2.0);
    const auto missed = hybrid::Simulator(no_rates, blind)
                            .run(0, hybrid::Vec::Zero(1), hybrid::Vec(), {0, 0.0}, {0, 5.0});
    CHECK(missed.events.back().name == "end");
    CHECK(missed.events.size() == 2);
  }

  TEST_CASE("euler: events fire at the first step end past the crossing (no refinement), on the "
            "grid k dt of the segment") {
    const Clock sys({{"cross", hybrid::Crossing::Falling}}, [](int, double t) { return 1.23456 - t; });
    hybrid::EulerBackend backend(hybrid::EulerOptions{0.01});
    const auto tr = run_clock(sys, backend);
    REQUIRE(tr.events.size() >= 2);
    CHECK(tr.events[1].name == "cross");
    // 124 steps of 0.01 s: the rounding of the step sum (1e-14) with margin.
    CHECK_NEAR(tr.events[1].t.seconds(0), 1.24, 0.0, 1e-12);
  }

  TEST_CASE("vibrocoat bench work-precision writes work_precision.csv with the contract columns, "
            "one row per scene and sweep point, none failed, and work_precision.png") {
    const char* bin = std::getenv("VIBROCOAT_BIN");
    REQUIRE_MESSAGE((bin != nullptr && std::filesystem::exists(bin)),
                    "VIBROCOAT_BIN not set or not built (run through ctest)");
    const auto dir = std::filesystem::temp_directory_path() /
                   ("vibrocoat_test_work_precision_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    const std::string cmd = std::string(bin) + " bench work-precision --budget 0.001 " +
                            "--max-repeats 1 --out '" + dir.string() + "' > /dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(dir / "work_precision.csv");
    REQUIRE(in.good());
    std::string header, line;
    std::getline(in, header);
    std::vector<std::string> columns;
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
    for (const char* needed : {"backend", "scene", "tolerance", "err_event_time", "err_psi",
                               "err_omega_circ", "seconds_per_run"}) {
      CAPTURE(needed);
      CHECK(std::find(columns.begin(), columns.end(), needed) != columns.end());
    }
    long rows = 0, failed = 0;
    while (std::getline(in, line)) {
      ++rows;
      failed += line.find(",failed") != std::string::npos ? 1 : 0;
    }
    const long points = static_cast<long>(wp::default_sweep().size()) + 1;  // + the reference
    CHECK(rows == static_cast<long>(wp::reference_scenes().size()) * points);
    CHECK(failed == 0);
    CHECK(std::filesystem::file_size(dir / "work_precision.png") > 1000);
    CHECK(std::filesystem::exists(dir / "work_precision_goals.json"));
    std::filesystem::remove_all(dir);
  }
}
