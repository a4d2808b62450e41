// SpinBarrier (dem_lite/spin_barrier.hpp): no thread passes a generation before every thread of
// the team has reached it, with spinning waits and with sleeping ones (OMP_WAIT_POLICY=passive).
#include <doctest/doctest.h>
#include <omp.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <string>

#include "dem_lite/spin_barrier.hpp"

using vibrocoat::dem::SpinBarrier;

namespace {
// Each thread publishes its step number, waits, and checks that the partner published the same
// step: a barrier that let one thread run ahead makes the partner read an older or newer step.
long lockstep_violations(long spins, int steps) {
  SpinBarrier barrier(spins);
  std::array<std::atomic<int>, 2> step{};
  std::atomic<long> bad{0};
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    for (int s = 1; s <= steps; ++s) {
      step[t].store(s, std::memory_order_relaxed);
      barrier.wait(team);
      if (team == 2 && step[1 - t].load(std::memory_order_relaxed) != s) ++bad;
      barrier.wait(team);  // nobody publishes s + 1 before both have read s
    }
  }
  return bad.load();
}
}  // namespace

TEST_SUITE("dem_lite threads") {
  TEST_CASE("SpinBarrier keeps two threads in lockstep, spinning and sleeping") {
    CHECK(lockstep_violations(300000, 20000) == 0);  // the default: spin, then sleep
    CHECK(lockstep_violations(0, 2000) == 0);        // passive: every wait sleeps at once
  }
  TEST_CASE("SpinBarrier's spin count follows OMP_WAIT_POLICY as libgomp reads it") {
    const char* was = std::getenv("OMP_WAIT_POLICY");
    const std::string saved = was ? was : "";
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    CHECK(vibrocoat::dem::wait_policy_spins() == 0);
    setenv("OMP_WAIT_POLICY", "active", 1);
    CHECK(vibrocoat::dem::wait_policy_spins() == (1L << 40));
    unsetenv("OMP_WAIT_POLICY");
    CHECK(vibrocoat::dem::wait_policy_spins() == 300000);
    if (was) setenv("OMP_WAIT_POLICY", saved.c_str(), 1);
    SpinBarrier one(1L << 40);
    for (int s = 0; s < 1000; ++s) one.wait(1);  // a team of one returns (else: hours of spinning)
  }
}
