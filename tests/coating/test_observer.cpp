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

TEST_CASE("to_drum_frame turns orientations as DrumState::to_drum turns vectors") {
  // A tablet whose axis points along world (0.6, 0, 0.8) in a drum turned by theta = 0.3: its
  // drum-frame axis is to_drum of that vector (rotation matrix arithmetic: round-off only).
  dem::DrumState drum;
  drum.theta = 0.3;
  drum.cos_t = std::cos(0.3);
  drum.sin_t = std::sin(0.3);
  drum.R = 0.1;
  const dem::Vec3 axis{0.6, 0, 0.8};
  const double ang = std::acos(0.8);  // about y: body z -> (sin ang, 0, cos ang)
  const dem::Quat q = dem::axis_angle({0, 1, 0}, ang);
  const std::vector<double> x{0.12}, y{-0.05}, z{0.01}, qw{q.w}, qx{q.x}, qy{q.y}, qz{q.z};
  DrumFrameBed bed;
  to_drum_frame(drum, 1, x.data(), y.data(), z.data(), qw.data(), qx.data(), qy.data(), qz.data(),
                Shape::Biconvex, 0, dem::BiconvexGeometry{}, 0.05, bed);
  const dem::Vec3 got = dem::body_z({bed.qw[0], bed.qx[0], bed.qy[0], bed.qz[0]});
  const dem::Vec3 want = drum.to_drum(axis), pos = drum.to_drum({0.12, -0.05, 0.01});
  CHECK_NEAR(got.x, want.x, 0, 1e-14);
  CHECK_NEAR(got.y, want.y, 0, 1e-14);
  CHECK_NEAR(got.z, want.z, 0, 1e-14);
  CHECK_NEAR(bed.x[0], pos.x, 0, 1e-15);
  CHECK_NEAR(bed.y[0], pos.y, 0, 1e-15);
  CHECK(bed.view.shape == Shape::Biconvex);
  CHECK(bed.view.qw == bed.qw.data());
}
}
