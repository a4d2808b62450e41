// Pass detection on synthetic exposure sequences with flicker: entry and leave times, merging of
// short gaps (hysteresis), censoring at both ends, cycle times and per-pass masses; and the
// visits among passes mixed with glimpses.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "coating/passes.hpp"
#include "coating/renewal.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::coating;

TEST_SUITE("coating passes") {
  TEST_CASE(
      "flicker shorter than the gap is one pass, a longer hole splits, censored ends are marked") {
    const double dt = 0.01;  // the evaluation interval
    const int K = 100;       // evaluations k = 0..99 cover [k dt, (k + 1) dt)
    // Exposed intervals per tablet (unit mass each).
    const std::vector<std::set<int>> on = {
        {10, 11, 12, 14, 15, 18, 19, 40, 41, 42, 43,
         44},                                 // flicker at 13 and 16-17: passes [10,20), [40,45)
        {0, 1, 2, 3, 4, 30, 31, 32, 33, 34},  // open at the start: censored, then [30,35)
        {50, 51, 52, 56, 57, 58},             // a 3-interval hole: two passes
        {95, 96, 97, 98, 99},                 // still open at the end
        {}};
    PassTracker tr(5, dt, 2.5 * dt);  // holes of 1-2 intervals merge, 3 split
    for (int k = 0; k < K; ++k) {
      std::vector<char> ex(5, 0);
      std::vector<double> m(5, 0);
      for (int i = 0; i < 5; ++i)
        if (on[i].count(k)) ex[i] = 1, m[i] = 1;
      tr.record((k + 1) * dt, ex, m);
    }
    const std::vector<Pass> closed = tr.passes(false), all = tr.passes(true);
    REQUIRE(closed.size() == 6);
    REQUIRE(all.size() == 7);
    // Round-off only: times are sums of (k + 1) dt products.
    const double e = 1e-12;
    CHECK(closed[0].tablet == 0);
    CHECK_NEAR(closed[0].enter, 0.10, 0, e);
    CHECK_NEAR(closed[0].leave, 0.20, 0, e);
    CHECK_NEAR(closed[0].mass, 7, 0, e);
    CHECK_NEAR(closed[1].enter, 0.40, 0, e);
    CHECK_NEAR(closed[1].residence(), 0.05, 0, e);
    CHECK(closed[2].tablet == 1);
    CHECK(closed[2].complete == 0);  // open when the spray opened
    CHECK(closed[3].complete == 1);
    CHECK_NEAR(closed[3].enter, 0.30, 0, e);
    CHECK(closed[4].tablet == 2);
    CHECK_NEAR(closed[4].leave, 0.53, 0, e);
    CHECK_NEAR(closed[5].enter, 0.56, 0, e);
    CHECK(all[6].tablet == 3);
    CHECK(all[6].complete == 0);
    CHECK_NEAR(all[6].enter, 0.95, 0, e);

    // Cycles: tablet 0 (0.40 - 0.10) and tablet 2 (0.56 - 0.50); tablet 1's starts censored.
    const PassStatistics s = pass_statistics(all);
    REQUIRE(s.cycle.size() == 2);
    CHECK_NEAR(s.cycle[0], 0.30, 0, e);
    CHECK_NEAR(s.cycle[1], 0.06, 0, e);
    CHECK(s.residence.size() == 5);  // complete passes only
  }

  TEST_CASE("visits keeps exactly the passes of at least the share of the mean pass mass, in order: glimpses mixed into a renewal process leave its cycle statistics as they were") {
    // 300 tablets, each a renewal process of visits to 200 s (cycles 0.55 s + gamma(2, 0.225 s),
    // residence uniform [0.1, 0.5] s, mass = residence kg), and 1-3 glimpses of 1e-5 kg (1e-4 of
    // a visit's mass) at random times inside each off-time. visits() must return the visit list
    // as built, so its cycle and residence moments equal the glimpse-free process's exactly,
    // while over all passes the glimpses cut the cycles short.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> residence(0.1, 0.5), unit(0, 1);
    std::gamma_distribution<double> off(2.0, 0.225);
    std::uniform_int_distribution<int> count(1, 3);
    std::vector<Pass> built, mixed;
    for (int i = 0; i < 300; ++i) {
      for (double e = unit(rng); e < 200;) {
        const double leave = e + residence(rng);
        built.push_back({e, leave, leave - e, i, 1});
        mixed.push_back(built.back());
        const double next = e + 0.55 + off(rng);  // residence <= 0.5 s: off-time >= 0.05 s
        std::vector<double> at(count(rng));
        for (double& g : at) g = leave + 0.01 + (next - leave - 0.03) * unit(rng);
        std::sort(at.begin(), at.end());
        for (double g : at) mixed.push_back({g, g + 0.002, 1e-5, i, 1});
        e = next;
      }
    }
    const std::vector<Pass> seen = visits(mixed, 0.01);
    REQUIRE(seen.size() == built.size());
    bool same = true;
    for (size_t k = 0; k < seen.size(); ++k)
      same = same && seen[k].enter == built[k].enter && seen[k].leave == built[k].leave &&
             seen[k].tablet == built[k].tablet;
    CHECK(same);
    const PassStatistics a = pass_statistics(seen), b = pass_statistics(built),
                         all = pass_statistics(mixed);
    CHECK(a.cycle_m.mean == b.cycle_m.mean);
    CHECK(a.cycle_m.std == b.cycle_m.std);
    CHECK(a.residence_m.mean == b.residence_m.mean);
    // the cycle's exact mean 0.55 + 0.45 = 1 s: 60,000 cycles of std 0.32 s give SE 0.0013 s
    CHECK_NEAR(b.cycle_m.mean, 1.0, 0, 0.006);
    CHECK(all.cycle_m.mean < 0.5 * b.cycle_m.mean);  // 2-4 passes per cycle with the glimpses
    // share 0 keeps every pass; no passes, no visits
    CHECK(visits(mixed, 0.0).size() == mixed.size());
    CHECK(visits({}, 0.01).empty());
  }
}
