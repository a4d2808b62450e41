// app/interrupt: a scope begun inside another (a sweep running a DEM point, in any thread) keeps
// the outer scope's signal flag, so the outer command stops too.
#include <doctest/doctest.h>

#include <csignal>
#include <thread>

#include "app/interrupt.hpp"

using namespace vibrocoat::app;

TEST_CASE("a nested InterruptScope, begun after the signal in another thread, neither clears the "
          "outer scope's flag nor replaces its handler") {
  const InterruptScope outer;
  CHECK(interrupt_requested() == 0);
  std::raise(SIGTERM);  // caught by the outer scope's handler: only the flag is set
  CHECK(interrupt_requested() == SIGTERM);
  std::thread([] {
    const InterruptScope inner;  // a point starting after the signal
    CHECK(interrupt_requested() == SIGTERM);
  }).join();
  CHECK(interrupt_requested() == SIGTERM);
}
