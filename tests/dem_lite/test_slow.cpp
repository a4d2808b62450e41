// Long DEM runs (ctest label "slow"): the default 800-tablet scene.
#include <doctest/doctest.h>

#include <cmath>

#include "dem_lite/simulation.hpp"

using namespace vibrocoat::dem;

TEST_SUITE("dem_lite slow") {

TEST_CASE("the 800-tablet bed at Fr 3, a/R 0.03 circulates toward increasing psi and stays in the drum") {
  DemConfig cfg;  // Table II defaults
  cfg.t_end = 0.6;
  cfg.skip = 0.2;
  cfg.threads = 1;  // robust on a shared machine (2-thread determinism: the fast suite)
  Simulation sim(cfg);
  sim.start();
  double worst = 0;
  while (!sim.done()) {
    sim.advance(5000);
    const World& w = sim.world();
    const auto& p = w.particles();
    for (int i = 0; i < w.size(); ++i)
      worst = std::fmax(worst, w.radius() - w.wall().distance({p.x[i], p.y[i], p.z[i]}, w.drum()));
  }
  const RunSummary s = sim.summarize();
  CHECK(worst < 0.02 * cfg.radius());
  CHECK(s.samples > 1000);
  CHECK(s.omega_mean > 0.2);  // rad/s; the article's DEM gives order 1 rad/s here
  CHECK_FALSE(s.dt_too_coarse);
}

}  // TEST_SUITE
