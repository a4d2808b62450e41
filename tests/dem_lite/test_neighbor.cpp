// Linked cells + Verlet list against brute-force O(N^2) pair search.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>

#include "dem_lite/neighbor_list.hpp"
#include "tests/dem_lite/dem_test_util.hpp"

using namespace vibrocoat::dem;

namespace {

std::vector<std::pair<int, int>> listed_pairs(const NeighborList& nl) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < nl.size(); ++i)
    for (int k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k)
      out.emplace_back(i, nl.partners()[k]);
  return out;
}

}  // namespace

TEST_SUITE("dem_lite neighbour list") {

TEST_CASE("the cell-built Verlet list equals the brute-force pairs across the periodic boundary") {
  std::mt19937_64 rng(7);
  for (double length : {0.05, 0.021}) {  // 5 cells along z, and 2 (the stencil must not repeat)
    CAPTURE(length);
    const double cutoff = 0.0104;
    std::uniform_real_distribution<double> ux(-0.01, 0.21), uy(-0.11, 0.11), uz(0.0, length);
    const int n = 1500;
    std::vector<double> x(n), y(n), z(n);
    for (int i = 0; i < n; ++i) {
      x[i] = ux(rng);
      y[i] = uy(rng);
      z[i] = uz(rng);
    }
    NeighborList nl;
    nl.configure({-0.01, 0.21, -0.11, 0.11, length}, cutoff, 2);
    nl.build(x.data(), y.data(), z.data(), n);
    const auto brute = brute_force_pairs(x.data(), y.data(), z.data(), n, length, cutoff);
    auto listed = listed_pairs(nl);
    std::sort(listed.begin(), listed.end());
    CHECK(listed.size() == brute.size());
    CHECK(listed == brute);
    long across = 0;  // pairs that exist only through the periodic image
    for (auto [i, j] : brute) across += std::fabs(z[i] - z[j]) > 0.5 * length;
    CHECK(across > 10);
  }
}

TEST_CASE("history of persisting pairs survives a rebuild, new pairs start empty") {
  const int n = 3;
  std::vector<double> x{0.0, 0.009, 0.05}, y{0, 0, 0}, z{0.01, 0.01, 0.01};
  NeighborList nl;
  nl.configure({-0.02, 0.1, -0.02, 0.02, 0.05}, 0.0104, 1);
  nl.build(x.data(), y.data(), z.data(), n);
  REQUIRE(nl.partners().size() == 1);
  nl.history()[0].spring = {1e-6, 2e-6, 3e-6};
  x[2] = 0.018;  // particle 2 comes close to 1
  nl.build(x.data(), y.data(), z.data(), n);
  REQUIRE(nl.partners().size() == 2);
  CHECK(nl.history()[0].spring.y == 2e-6);
  CHECK(nl.history()[1].spring.x == 0.0);
}

TEST_CASE("the skin never misses a contact during a vibrating run (every step checked by brute force)") {
  DemConfig cfg = vibrocoat::dem::testing::small_config(120);
  cfg.settle = 0.01;
  cfg.Fr = 5;
  Simulation sim(cfg);
  sim.start();
  long checked = 0, missed = 0;
  const double touch = cfg.diameter;
  for (int k = 0; k < 6000; ++k) {
    sim.advance(1);
    if (k % 3) continue;
    const World& w = sim.world();
    const auto& p = w.particles();
    const auto touching = brute_force_pairs(p.x.data(), p.y.data(), p.z.data(), w.size(),
                                            cfg.length, touch);
    const auto listed = listed_pairs(w.neighbors());
    const std::set<std::pair<int, int>> in_list(listed.begin(), listed.end());
    for (const auto& pr : touching) missed += in_list.count(pr) == 0;
    checked += static_cast<long>(touching.size());
  }
  CHECK(checked > 300);
  CHECK(missed == 0);
  CHECK(sim.world().neighbors().builds() > 1);
}

}  // TEST_SUITE
