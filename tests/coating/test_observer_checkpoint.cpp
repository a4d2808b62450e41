// The coating observer's checkpoint state is read as hostile input (the fuzzer restores sprayed
// checkpoints, tests/fuzz/): an evaluation count beyond the restored step, a non-finite mass, an
// open-pass flag that is not 0 or 1, a closed pass of a tablet the scene does not have, a pass
// tracker of another interval are each refused by name; the untouched state restores.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "coating/coating_observer.hpp"
#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/simulation.hpp"

using namespace vibrocoat;
using namespace vibrocoat::coating;

namespace {

constexpr int kTablets = 20;

dem::DemConfig scene() {
  dem::DemConfig c;
  c.particles = kTablets;
  c.settle = 0.01;
  c.t_end = 0.03;
  c.skip = 0.0;
  c.threads = 1;
  return c;
}

SprayConfig spray() {
  SprayConfig s;
  s.start = 0.0;
  s.interval = 1e-3;
  s.gap = 2e-3;  // short: passes close within the run
  s.rays = 200;
  s.cone_angle = 90;
  s.nozzle = {0.1, 0.0, -1};
  s.rate = 1e-3;
  return s;
}

template <class T>
void poke(std::string& s, size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof v);
}

void refused(const std::string& payload, const std::string& what) {
  dem::Simulation sim(scene());
  CoatingObserver obs(spray(), sim.world());
  sim.attach(&obs);
  CHECK_THROWS_WITH_AS(sim.restore(dem::wrap_checkpoint(payload, dem::kCheckpointVersion)),
                       doctest::Contains(what.c_str()), std::runtime_error);
}

}  // namespace

TEST_CASE("a restored coating state with a count beyond the step, a NaN mass, a bad flag, a pass "
          "of tablet N of N or another interval is refused by name, and the untouched one restores") {
  dem::Simulation sim(scene());
  CoatingObserver obs(spray(), sim.world());
  sim.attach(&obs);
  sim.start();
  sim.advance(sim.total_steps());
  REQUIRE(!obs.passes().passes(false).empty());  // closed passes to corrupt
  const std::string payload = dem::unwrap_checkpoint(sim.checkpoint(), dem::kCheckpointVersion);
  {
    dem::Simulation again(scene());
    CoatingObserver o(spray(), again.world());
    again.attach(&o);
    again.restore(dem::wrap_checkpoint(payload, dem::kCheckpointVersion));
    CHECK(dem::unwrap_checkpoint(again.checkpoint(), dem::kCheckpointVersion) == payload);
  }
  // CoatingObserver::save's layout after its key: evaluations, three totals, four per-tablet
  // vectors, then the pass tracker (interval, gap, first time, open flags, three per-tablet
  // vectors, closed passes).
  const size_t state = payload.rfind(obs.key()) + obs.key().size();
  const size_t vec = 8 + 8 * kTablets;
  const size_t tracker = state + 32 + 4 * vec;
  const size_t open = tracker + 24;
  const size_t closed = open + 8 + kTablets + 3 * vec;
  std::string bad = payload;
  poke<std::int64_t>(bad, state, 1000000);
  refused(bad, "the spray evaluation count is 1000000, outside [0, ");
  bad = payload;
  poke<double>(bad, state + 32 + 8, std::numeric_limits<double>::quiet_NaN());
  refused(bad, "a per-tablet coating figure is nan");
  bad = payload;
  poke<char>(bad, open + 8, 2);
  refused(bad, "an open-pass flag is not 0 or 1");
  bad = payload;
  poke<std::int32_t>(bad, closed + 8 + 24, kTablets);
  refused(bad, "a pass's tablet is 20, outside [0, 19]");
  bad = payload;
  poke<double>(bad, tracker, 5e-4);
  refused(bad, "the spray passes were tracked with interval");
}
