// Statistics of the measurements against synthetic data with known answers.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tests/support/near.hpp"
#include "dem_lite/measurements.hpp"
#include "tests/dem_lite/dem_test_util.hpp"

using namespace vibrocoat::dem;

TEST_SUITE("dem_lite measurements") {

TEST_CASE("a two-Gaussian mixture 4 sigma apart is bimodal, one Gaussian and a skewed gamma are not") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> a(0.0, 0.5), b(2.0, 0.5);
  std::gamma_distribution<double> gam(2.0, 1.0);
  std::vector<double> mix, one, skew;
  for (int i = 0; i < 4000; ++i) {
    mix.push_back(i % 2 ? a(rng) : b(rng));
    one.push_back(a(rng));
    skew.push_back(gam(rng));
  }
  const Bimodality bm = bimodality(mix);
  CHECK(bm.bimodal);
  // 2000 samples per mode: D has a sampling error of ~1.8% (means and stds); 3.3 sigma.
  CHECK_NEAR(bm.fit.ashman_d, 4.0, 0.06, 0.0);
  CHECK(bm.sarle > 5.0 / 9.0);
  CHECK_FALSE(bimodality(one).bimodal);
  CHECK(bimodality(one).sarle < 5.0 / 9.0);
  CHECK_FALSE(bimodality(skew).bimodal);
}

TEST_CASE("Sarle's coefficient of a uniform sample is 5/9") {
  std::vector<double> u;
  for (int i = 0; i < 20000; ++i) u.push_back((i + 0.5) / 20000);
  // Deterministic midpoints: only the O(1/n) small-sample correction of the kurtosis remains.
  CHECK_NEAR(sarle_coefficient(u), 5.0 / 9.0, 1e-3, 0.0);
}

TEST_CASE("the subharmonic ratio of y = sin(w t) + 0.4 sin(w t / 2 + 1) is 0.4, alternation is 1 for period 2") {
  const double T = 0.05;
  std::vector<CentroidSample> c;
  for (int k = 0; k < 32 * 40; ++k) {
    const double t = 0.5 + k * T / 32, w = 2 * std::numbers::pi / T;
    const double y = 1e-3 * std::sin(w * t) + 4e-4 * std::sin(0.5 * w * t + 1.0);
    c.push_back({t, y, y});
  }
  const Subharmonic s = subharmonic(c, T);
  // Whole periods of both frequencies, sampled 32 per period: the DFT is exact to round-off.
  CHECK_NEAR(s.ratio, 0.4, 1e-9, 0.0);
  CHECK(s.periods == 38);
  CHECK_NEAR(s.strobe_alternation, 1.0, 1e-9, 0.0);
  for (auto& q : c) q.y = q.y_drum = 1e-3 * std::sin(2 * std::numbers::pi / T * q.t);
  const Subharmonic p1 = subharmonic(c, T);
  CHECK(p1.ratio < 1e-3);
}

TEST_CASE("omega_circ alternating 1.2 / 0.6 rad/s between cycles has alternation 1, constant cycles give 0") {
  const double T = 0.05;
  std::vector<OmegaSample> s, flat;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.7);  // per-sample spread that hides the modes
  for (int k = 0; k < 30; ++k)
    for (int i = 0; i < 400; ++i) {
      const double t = 0.5 + k * T + (i % 8) * T / 8;
      s.push_back({t, i, (k % 2 ? 0.6 : 1.2) + noise(rng)});
      flat.push_back({t, i, 0.9});
    }
  const CycleAlternation a = cycle_alternation(s, T);
  CHECK(a.cycles == 30);
  // 6000 samples of noise 0.7 per parity: standard error 0.009 rad/s; 4 sigma.
  CHECK_NEAR(a.even_mean, 1.2, 0.0, 0.036);
  CHECK_NEAR(a.odd_mean, 0.6, 0.0, 0.036);
  CHECK(a.alternation > 0.95);
  CHECK_FALSE(bimodality([&] {
    std::vector<double> v;
    for (const auto& q : s) v.push_back(q.omega);
    return v;
  }()).bimodal);  // the pooled samples are not bimodal: the alternation is what shows period 2
  CHECK(cycle_alternation(flat, T).alternation == 0.0);
}

TEST_CASE("omega_circ samples a rigidly rotating bed at its rotation rate with the lag of one period") {
  // Tablets carried round the drum centre at 2 rad/s (no contact forces: gravity almost off,
  // tablets far apart): every near-wall sample must read 2 rad/s.
  DemConfig cfg = vibrocoat::dem::testing::impact_config(2e-6);
  cfg.particles = 3;
  cfg.settle = 0.0;
  cfg.a_over_R = 1e-6;  // the drum barely moves
  cfg.t_end = 0.3;
  cfg.skip = 0.0;
  cfg.lag = 0.01;
  Simulation sim(cfg);
  const double rho = cfg.R - cfg.radius() - 1e-4;
  std::vector<Vec3> pos;
  for (int i = 0; i < 3; ++i) {
    const double psi = -1.0 + 0.8 * i;
    pos.push_back({cfg.R + rho * std::sin(psi), -rho * std::cos(psi), 0.01 + 0.012 * i});
  }
  World& w = sim.world();
  w.set_particles(pos);
  // Free flight along the tangent at 2 rho rad/s; within one lag (0.01 s) the path moves out by
  // 2e-4 rho, less than the 0.1 mm gap to the wall, so no contact disturbs it.
  for (int i = 0; i < 3; ++i) {
    const double psi = -1.0 + 0.8 * i;
    w.particles().vx[i] = 2.0 * rho * std::cos(psi);
    w.particles().vy[i] = 2.0 * rho * std::sin(psi);
  }
  w.prepare();
  sim.advance(static_cast<long>(0.012 / cfg.dt));
  const auto& samples = sim.measurements().omega_samples();
  REQUIRE(samples.size() >= 3);
  CHECK_NEAR(sim.measurements().lag(), 0.01, 1e-12, 0.0);  // the configured lag, unchanged
  // Along the tangent line from the circle the polar angle advances by atan(v t / rho).
  const double expected = std::atan(2.0 * 0.01) / 0.01;
  // Straight free flight is exact in Verlet; the drum centre moves by a = 1e-7 m, which turns
  // the 0.02 rad angle by ~1e-6 rad: rel 1e-4.
  CHECK_NEAR(samples.front().omega, expected, 1e-4, 0.0);
}

}  // TEST_SUITE
