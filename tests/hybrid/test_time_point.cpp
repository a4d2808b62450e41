#include <doctest/doctest.h>

#include <cmath>

#include "tests/support/near.hpp"
#include "hybrid/time_point.hpp"

using vibrocoat::hybrid::TimePoint;

TEST_SUITE("hybrid.time_point") {
  TEST_CASE("rebasing moves whole periods into the cycle count and keeps the local time exact") {
    const double T = 0.0634;
    const TimePoint t = TimePoint{7, 3.5 * T}.rebased(T);
    CHECK(t.cycles == 10);
    CHECK_NEAR(t.tau, 0.5 * T, 0.0, 1e-16);  // 3.5 T - 3 T: the rounding of one subtraction
    CHECK(t.tau >= 0.0);
    CHECK(t.tau < T);
  }

  TEST_CASE("1e5 cycles out, rebasing and re-expressing keep the local time to the ulp") {
    const double T = 0.0634, tau = 0.0123456789;
    const TimePoint late{100000, tau};
    CHECK(late.rebased(T).tau == tau);
    CHECK(late.rebased(T).cycles == 100000);
    // Seen from one cycle earlier the same instant is tau + T, exact to the rounding of one sum.
    CHECK_NEAR(late.tau_from(99999, T), tau + T, 0.0, 1e-16);
    // A local time that overflows its period is moved into the cycle count, not rounded away.
    const TimePoint over = TimePoint{100000, tau + 3 * T}.rebased(T);
    CHECK(over.cycles == 100003);
    CHECK(std::fabs(over.tau - tau) < 4e-17);
  }
}
