// The renewal formula (Eq. 1-2) against a Monte-Carlo renewal process with known cycle and
// residence distributions, the pass-based estimator against the distributions' moments, and the
// cycles' memory against data/coating/analyse.py's numpy implementation on a committed DEM run.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "coating/renewal.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::coating;

namespace {

struct Process {
  std::vector<double> mass;  // per tablet at time t
  std::vector<Pass> passes;
};

/// `tablets` independent renewal processes up to time t: cycles from `cycle`, a residence (the
/// reward, credited at entry) from `residence`, entries at the renewal epochs.
template <class C, class T>
Process simulate(int tablets, double t, C cycle, T residence, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Process p;
  for (int i = 0; i < tablets; ++i) {
    double s = cycle(rng), m = 0;
    while (s <= t) {
      const double r = residence(rng);
      m += r;
      p.passes.push_back({s, s + r, r, i, 1});
      s += cycle(rng);
    }
    p.mass.push_back(m);
  }
  return p;
}

}  // namespace

TEST_SUITE("coating renewal") {
  TEST_CASE("Eq. 1 predicts the Monte-Carlo CoV of a renewal-reward process (gamma, lognormal)") {
    // 4000 tablets: the sampling error of a CoV estimate is ~CoV / sqrt(2 n) = 1.1 %; the
    // asymptotic formula's own error is O(mu_C / t) = 0.5 %: 5 % covers both with margin.
    const int n = 4000;
    const double t = 400;
    double mu_c, sd_c, mu_r, sd_r;
    Process p;
    SUBCASE("gamma cycles (k 4, scale 0.5), lognormal residence (0, 0.5)") {
      mu_c = 2.0, sd_c = 1.0;
      mu_r = std::exp(0.125), sd_r = mu_r * std::sqrt(std::exp(0.25) - 1);
      std::gamma_distribution<double> c(4.0, 0.5);
      std::lognormal_distribution<double> r(0.0, 0.5);
      p = simulate(
          n, t, [&](auto& g) { return c(g); }, [&](auto& g) { return r(g); }, 1);
    }
    SUBCASE("lognormal cycles (0.5, 0.8), gamma residence (k 2, scale 0.1)") {
      mu_c = std::exp(0.5 + 0.32), sd_c = mu_c * std::sqrt(std::exp(0.64) - 1);
      mu_r = 0.2, sd_r = std::sqrt(2.0) * 0.1;
      std::lognormal_distribution<double> c(0.5, 0.8);
      std::gamma_distribution<double> r(2.0, 0.1);
      p = simulate(
          n, t, [&](auto& g) { return c(g); }, [&](auto& g) { return r(g); }, 2);
    }
    const double predicted = renewal_cov(mu_c, sd_c, mu_r, sd_r, t);
    CHECK_NEAR(cov(p.mass), predicted, 0.05, 0);
    // The estimator from the passes recovers the moments: ~1e6 passes give sub-percent sampling
    // errors, and dropping the cycle that straddles t (longer than average: the inspection paradox)
    // biases sigma_C low by O(1 / cycles per tablet) ~ 1 %: 2 %. Its bootstrap interval brackets it
    // and is a few percent wide (the sampling error alone, not that bias).
    const Estimate e = cov_renewal(p.passes, n, t, false, 200, 5);
    CHECK_NEAR(e.value, predicted, 0.02, 0);
    CHECK(e.lo < e.value);
    CHECK(e.hi > e.value);
    CHECK(e.hi - e.lo < 0.1 * predicted);
    const Estimate d = cov_direct(p.mass, 200, 6);
    CHECK(d.lo < d.value);
    CHECK(d.hi > d.value);
  }

  TEST_CASE("CoV falls as t^(-1/2): the Monte-Carlo CoV at 4 t is half that at t") {
    // Same process at t = 100 and t = 400 (independent draws): the ratio's sampling error is ~1.6 %
    // per CoV, the finite-t correction O(mu_C / t) ~ 2 % at t = 100: 6 %.
    std::gamma_distribution<double> c(4.0, 0.5);
    std::lognormal_distribution<double> r(0.0, 0.5);
    const Process a = simulate(
        4000, 100, [&](auto& g) { return c(g); }, [&](auto& g) { return r(g); }, 3);
    const Process b = simulate(
        4000, 400, [&](auto& g) { return c(g); }, [&](auto& g) { return r(g); }, 4);
    CHECK_NEAR(cov(b.mass) / cov(a.mass), 0.5, 0.06, 0);
  }

  TEST_CASE("cycle_memory, Eq. 2 with memory, the window decay and the visits' renewal statistics on a committed sphere run's passes equal analyse.py's numpy values") {
    // Proves the library's memory estimates, window decay and visits against a second implementation
    // sharing no code (numpy, two-pass variances), both reading the same passes.csv (9
    // significant digits): agreement to round-off, 1e-9 relative.
    const char* src = std::getenv("VIBROCOAT_SOURCE");
    REQUIRE_MESSAGE(src != nullptr, "VIBROCOAT_SOURCE is not set (run the test through ctest)");
    const std::filesystem::path dir = std::filesystem::path(src) / "data/coating";
    std::ifstream csv(dir / "sphere_fr2/passes.csv");
    REQUIRE(csv);
    std::string line;
    std::getline(csv, line);
    REQUIRE(line == "particle,pass,enter,leave,residence,mass,complete,cycle_to_next");
    std::vector<Pass> passes;
    int tablets = 0;
    while (std::getline(csv, line)) {
      std::stringstream row(line);
      std::string cell[8];
      for (auto& c : cell) std::getline(row, c, ',');
      Pass p;
      p.tablet = std::stoi(cell[0]);
      p.enter = std::stod(cell[2]);
      p.leave = std::stod(cell[3]);
      p.mass = std::stod(cell[5]);
      p.complete = std::stoi(cell[6]);
      passes.push_back(p);
      tablets = std::max(tablets, p.tablet + 1);
    }
    std::ifstream in(dir / "analysis/analysis.json");
    const auto all = nlohmann::json::parse(in);
    const nlohmann::json* ref = nullptr;
    for (const auto& c : all)
      if (c.at("case") == "sphere_fr2") ref = &c;
    REQUIRE(ref != nullptr);
    REQUIRE(tablets == ref->at("tablets").get<int>());
    const CycleMemory m = cycle_memory(passes);
    CHECK_NEAR(m.lag1_correlation, ref->at("cycle_lag1_correlation").get<double>(), 1e-9, 0);
    CHECK_NEAR(m.variance_inflation, ref->at("cycle_variance_inflation").get<double>(), 1e-9, 0);
    const double t = ref->at("coating_time").get<double>();
    CHECK_NEAR(cov_renewal_memory(passes, tablets, t, 0, 1).value,
               ref->at("renewal_inflated").at("t_end").get<double>(), 1e-9, 0);
    const WindowDecay d = window_decay(passes, tablets, t, 0, 1);
    CHECK_NEAR(d.exponent.value, ref->at("window_decay").at("value").get<double>(), 1e-9, 0);
    CHECK_NEAR(d.cov_span.value, ref->at("window_decay").at("cov_span").get<double>(), 1e-9, 0);
    // the visits (analyse.py's VISIT_SHARE 0.01, the spray's default visit_share)
    const std::vector<Pass> seen = visits(passes, 0.01);
    const nlohmann::json& v = ref->at("visits");
    CHECK_NEAR(static_cast<double>(seen.size()) / static_cast<double>(passes.size()),
               v.at("share").get<double>(), 1e-12, 0);
    CHECK_NEAR(cov_renewal(seen, tablets, t, false, 0, 1).value, v.at("eq2").get<double>(), 1e-9, 0);
    CHECK_NEAR(cov_renewal(seen, tablets, t, true, 0, 1).value, v.at("eq1").get<double>(), 1e-9, 0);
    CHECK_NEAR(cycle_memory(seen).variance_inflation,
               v.at("cycle_variance_inflation").get<double>(), 1e-9, 0);
  }

  TEST_CASE("moments and the direct CoV of a hand-computed sample") {
    // {1, 2, 3, 4}: mean 2.5, sample std sqrt(5/3), CoV sqrt(5/3)/2.5 (exact up to round-off).
    const Moments m = moments({1, 2, 3, 4});
    CHECK_NEAR(m.mean, 2.5, 1e-15, 0);
    CHECK_NEAR(m.std, std::sqrt(5.0 / 3.0), 1e-15, 0);
    CHECK_NEAR(cov({1, 2, 3, 4}), std::sqrt(5.0 / 3.0) / 2.5, 1e-15, 0);
  }
}
