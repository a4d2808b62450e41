// Pass detection on synthetic exposure sequences with flicker: entry and leave times, merging of
// short gaps (hysteresis), censoring at both ends, cycle times and per-pass masses.
#include <doctest/doctest.h>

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
}
