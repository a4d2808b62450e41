// The coating observer on a DEM: mass conservation (deposited + missed = sprayed, the tablets'
// masses sum to the deposit), ray and zone methods, and bit-for-bit checkpoint-resume.
#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "coating/coating_observer.hpp"
#include "dem_lite/simulation.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat;
using namespace vibrocoat::coating;

namespace {

dem::DemConfig small_dem(int particles) {
  dem::DemConfig c;
  c.particles = particles;
  c.settle = 0.05;
  c.t_end = 0.06;
  c.skip = 0.0;
  c.threads = 1;
  return c;
}

SprayConfig fast_spray() {
  SprayConfig s;
  s.start = 0.0;
  s.interval = 1e-3;
  s.rays = 500;
  s.cone_angle = 90;  // wide: some rays reach the wall past the small bed
  s.nozzle = {0.1, 0.0, -1};
  s.rate = 1e-3;
  return s;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

}  // namespace

TEST_SUITE("coating observer") {
  TEST_CASE("mass is conserved: deposited + missed = sprayed and the tablets hold the deposit") {
    const dem::DemConfig cfg = small_dem(150);
    SprayConfig spray = fast_spray();
    SUBCASE("rays") {}
    SUBCASE("zone") {
      spray.method = SprayMethod::Zone;
      spray.zone_bottom = -0.08;
    }
    dem::Simulation sim(cfg);
    CoatingObserver obs(spray, sim.world());
    sim.attach(&obs);
    sim.start();
    sim.advance(sim.total_steps());
    // 60 intervals of 1 ms at 1 g/s: 6e-5 kg; sums of ~3e4 terms: round-off well below 1e-12.
    CHECK(obs.evaluations() == 60);
    CHECK_NEAR(obs.sprayed_mass(), 60 * 1e-3 * obs.interval(), 1e-12, 0);
    CHECK_NEAR(obs.deposited_mass() + obs.missed_mass(), obs.sprayed_mass(), 1e-12, 0);
    CHECK_NEAR(sum(obs.mass()), obs.deposited_mass(), 1e-12, 0);
    CHECK(obs.deposited_mass() > 0.2 * obs.sprayed_mass());  // both parts are real, not zero
    if (spray.method == SprayMethod::Rays) CHECK(obs.missed_mass() > 0);
  }

  TEST_CASE("the coating state survives checkpoint-resume bit for bit") {
    dem::DemConfig cfg = small_dem(120);
    cfg.Fr = 4;
    const SprayConfig spray = fast_spray();
    dem::Simulation full(cfg);
    CoatingObserver a(spray, full.world());
    full.attach(&a);
    full.start();
    full.advance(full.total_steps());

    dem::Simulation first(cfg);
    CoatingObserver b(spray, first.world());
    first.attach(&b);
    first.start();
    first.advance(full.total_steps() / 2 + 17);  // mid-interval
    const std::string saved = first.checkpoint();

    dem::Simulation second(cfg);
    CoatingObserver c(spray, second.world());
    second.attach(&c);
    second.restore(saved);
    second.advance(second.total_steps());
    CHECK(second.checkpoint() == full.checkpoint());  // world, measurements and coating state
    CHECK(c.mass() == a.mass());
    CHECK(c.passes().passes(true).size() == a.passes().passes(true).size());
    CHECK(a.deposited_mass() > 0);

    // A coating checkpoint does not resume a run without the spray, nor one with another spray.
    dem::Simulation plain(cfg);
    CHECK_THROWS_AS(plain.restore(saved), std::runtime_error);
    SprayConfig other = spray;
    other.rays = 501;
    dem::Simulation third(cfg);
    CoatingObserver d(other, third.world());
    third.attach(&d);
    CHECK_THROWS_AS(third.restore(saved), std::runtime_error);
  }
}
