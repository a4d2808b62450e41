#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulator.hpp"
#include "tests/hybrid/backends.hpp"

using namespace vibrocoat;
using hybrid::models::BouncingBall;
using hybrid::models::BouncingBallParams;

namespace {

std::vector<double> impact_times(const hybrid::Trajectory& tr) {
  std::vector<double> t;
  for (const auto& e : tr.events)
    if (e.name == "impact") t.push_back(e.t.seconds(0));
  return t;
}

hybrid::Vec drop(double h) { hybrid::Vec x(2); x << h, 0.0; return x; }

}  // namespace

TEST_SUITE("hybrid.bouncing_ball") {
  TEST_CASE_TEMPLATE("impact times match t_k = t_1 + 2 v_1 (e + ... + e^(k-1)) / g to 1e-10 s", B,
                     test::TightCvode, test::TightCvodeBdf, test::Analytic) {
    const BouncingBallParams prm{9.81, 0.5, 1e-3, 0.05};
    const BouncingBall ball(prm);
    B backend;
    hybrid::Simulator sim(ball, backend);
    const auto tr = sim.run(BouncingBall::kFlight, drop(1.0), hybrid::Vec(), {0, 0.0}, {0, 3.0});
    const auto t = impact_times(tr);
    REQUIRE(t.size() >= 8);
    const double t1 = std::sqrt(2.0 / prm.g), v1 = prm.g * t1;
    double expected = t1, rebound = v1;
    for (size_t k = 0; k < 8; ++k) {
      CHECK(std::fabs(t[k] - expected) < 1e-10);
      rebound *= prm.e;
      expected += 2 * rebound / prm.g;
    }
  }

  TEST_CASE_TEMPLATE("the capture policy ends the bounces just before the Zeno time t1(1+e)/(1-e)", B,
                     test::TightCvode, test::Analytic) {
    const BouncingBallParams prm{9.81, 0.5, 1e-3, 0.05};
    const BouncingBall ball(prm);
    B backend;
    hybrid::Simulator sim(ball, backend);
    const auto tr = sim.run(BouncingBall::kFlight, drop(1.0), hybrid::Vec(), {0, 0.0}, {0, 3.0});
    const double t1 = std::sqrt(2.0 / prm.g);
    const double t_zeno = t1 * (1 + prm.e) / (1 - prm.e);
    double t_capture = -1;
    for (const auto& e : tr.events)
      if (e.name == "capture") t_capture = e.t.seconds(0);
    REQUIRE(t_capture > 0);
    // Remaining flight time after the capture is 2 v_c/(g (1-e)) with v_c < capture_speed/e.
    CHECK(t_capture < t_zeno);
    CHECK(t_zeno - t_capture < 2 * (prm.capture_speed / prm.e) / (prm.g * (1 - prm.e)));
    CHECK(tr.final_mode == BouncingBall::kRest);
  }

  TEST_CASE("without a capture policy the simulator's Zeno guard stops the run with an error") {
    const BouncingBall ball(BouncingBallParams{9.81, 0.5, 0.0, 0.05});
    test::Analytic backend;
    hybrid::SimulatorOptions o;
    o.zeno_events = 50;
    o.zeno_window = 1e-3;
    hybrid::Simulator sim(ball, backend, o);
    CHECK_THROWS_AS(sim.run(BouncingBall::kFlight, drop(1.0), hybrid::Vec(), {0, 0.0}, {0, 3.0}),
                    hybrid::NumericalError);
  }

  TEST_CASE("a guard that starts at zero does not re-fire at its own reset") {
    const BouncingBall ball(BouncingBallParams{9.81, 0.5, 1e-3, 0.05});
    test::TightCvode backend;
    hybrid::Simulator sim(ball, backend);
    const auto tr = sim.run(BouncingBall::kFlight, drop(1.0), hybrid::Vec(), {0, 0.0}, {0, 3.0});
    const auto t = impact_times(tr);
    for (size_t k = 1; k < t.size(); ++k) CHECK(t[k] - t[k - 1] > 1e-6);
  }
}
