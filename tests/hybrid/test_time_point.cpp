#include <doctest/doctest.h>

#include <cmath>

#include "hybrid/time_point.hpp"

using vibrocoat::hybrid::TimePoint;

TEST_SUITE("hybrid.time_point") {
  TEST_CASE("rebasing moves whole periods into the cycle count and keeps the local time exact") {
    const double T = 0.0634;
    const TimePoint t = TimePoint{7, 3.5 * T}.rebased(T);
    CHECK(t.cycles == 10);
    CHECK(t.tau == doctest::Approx(0.5 * T).epsilon(1e-15));
    CHECK(t.tau >= 0.0);
    CHECK(t.tau < T);
  }

  TEST_CASE("a local time after 1e5 cycles carries the same phase as in the first cycle") {
    const double T = 0.0634, tau = 0.0123456789;
    const TimePoint late{100000, tau};
    // The phase is taken from tau alone: bit-identical, while t = 1e5 T + tau as one double
    // would lose about 1e-12 s.
    CHECK(late.rebased(T).tau == tau);
    const double naive = std::fmod(1e5 * T + tau, T);
    CHECK(std::fabs(naive - tau) > 0.0);
  }
}
