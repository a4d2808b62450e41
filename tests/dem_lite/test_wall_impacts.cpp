// The wall-impact record (dem_lite/wall_impacts.hpp) against the closed-form limits of the
// contact law for a sphere without spin dropped at an angle on a flat plate, and its bookkeeping
// (thread count, checkpoints, the fitted statistics).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "dem_lite/wall_impacts.hpp"
#include "tests/dem_lite/dem_test_util.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::dem;

namespace {

/// A flat wall (the bottom plate of a 96-plate drum of radius 1 m, 65 mm wide), a drum that
/// moves by less than 1e-7 m/s (a/R 1e-6, Fr 1e-9: the vibration starts at once so that the
/// record runs, settle 0), almost no gravity, the article's contact law.
DemConfig flat_config(double mu) {
  DemConfig c;
  c.particles = 1;
  c.R = 1.0;
  c.wall = WallKind::Plates;
  c.a_over_R = 1e-6;
  c.Fr = 1e-9;
  c.g = 1e-12;
  c.settle = 0;
  c.skip = 0;
  c.mu_wall = mu;
  c.threads = 1;
  return c;
}

constexpr double kFlight = 2e-3;  // s of flight before the contact (more than the 1 ms gap)

/// The one body of `w`, `lift` above the bottom plate and started back by its tangential flight
/// (so that the contact is at the plate's middle), moving at vn into and vt along the plate (+x):
/// the first impact recorded.
WallImpact first_impact(World& w, double lift, double vn, double vt) {
  const DemConfig& cfg = w.config();
  auto& p = w.particles();
  p.x = {cfg.R - kFlight * vt};
  p.y = {-cfg.R + lift + kFlight * vn};
  p.vx = {vt};
  p.vy = {-vn};
  WallImpacts rec(w);
  w.record_wall_impacts(&rec);
  w.prepare();
  std::vector<WallImpact> got;
  for (int k = 0; k < 4000 && got.empty(); ++k) {
    w.advance(100);
    got = rec.impacts();
  }
  REQUIRE(got.size() == 1);
  return got[0];
}

/// A sphere without spin dropped at vn, vt.
WallImpact drop(const DemConfig& cfg, double vn, double vt) {
  World w(cfg);
  w.set_particles({{0, 0, 0.5 * cfg.length}});
  return first_impact(w, cfg.radius(), vn, vt);
}

}  // namespace

TEST_SUITE("dem_lite wall impacts") {

/// (7/2) mu (1 + e) v_n: the rigid sphere's rolling threshold, with e measured on a grazing
/// landing at the same v_n (the restitution of the Kuwabara-Kono law depends on v_n only).
double rolling_threshold(const DemConfig& cfg, double vn) {
  const WallImpact r = drop(cfg, vn, 1e-3);
  return 3.5 * cfg.mu_wall * (1 + r.vn_after / r.vn_before) * vn;
}

// While the contact point slips the capped Mindlin spring carries exactly mu F_n in a fixed
// direction, so dv_t = -mu P holds to round-off (measured: 1e-12 of mu P).
TEST_CASE("a sphere without spin slipping through its impact loses mu (1 + e) v_n of the centre's v_t, e from its rebound") {
  for (const double mu : {0.2, 0.9})
    for (const double vn : {0.1, 0.3, 0.6}) {
      const DemConfig cfg = flat_config(mu);
      const double vt = 2.0 * rolling_threshold(cfg, vn);
      const WallImpact r = drop(cfg, vn, vt);
      CAPTURE(mu);
      CAPTURE(vn);
      const double e = r.vn_after / r.vn_before;
      CHECK(r.sticks == 0);
      CHECK(r.timed_out == 0);
      CHECK(e > 0.7);  // the rebound: calibrated 0.8 at 0.2 m/s, falling with speed
      CHECK(e < 0.9);
      CHECK_NEAR(r.vn_before, vn, 1e-9, 0.0);
      CHECK_NEAR(r.vt_before, vt, 1e-9, 0.0);
      CHECK_NEAR(r.vt_after - r.vt_before, -mu * (1 + e) * r.vn_before, 1e-9, 0.0);
      CHECK_NEAR(r.impulse_n, (1 + e) * r.vn_before, 1e-9, 0.0);  // no other force
      CHECK_NEAR(r.impulse_t, r.vt_after - r.vt_before, 1e-9, 0.0);
      CHECK_NEAR(r.vt_cross_after, 0.0, 0.0, 1e-12);
      // The contact point (no spin before) loses (7/2) mu P: the torque adds 5/2 of it, on the
      // lever r - delta (measured: less by 0.1-0.4 % of it at v_n 0.1-0.6 m/s; so 1 %).
      CHECK_NEAR(r.slip_before, vt, 1e-9, 0.0);
      CHECK_NEAR(r.slip_after - r.slip_before, -3.5 * mu * r.impulse_n, 1e-2, 0.0);
      CHECK(std::isnan(r.axis_angle));
    }
}

// Measured at mu 0.9, v_n 0.3 m/s: the slip stops below the threshold and goes on above it to
// within 1 % of it (between 0.99 and 1.00); so 3 % either side. Where it stops the capped spring
// takes over: the contact point rebounds elastically (Mindlin), so the centre keeps 5/7 of v_t
// only near the threshold, where the spring has little left to return: |keep - 5/7| measured
// 0.003 / 0.009 / 0.031 at 0.99 / 0.97 / 0.9 of it (and 0.64-0.86 deeper in: docs/dem.md).
TEST_CASE("a sphere without spin stops slipping when |v_t| <= (7/2) mu (1 + e) v_n and its centre keeps 5/7 of v_t at that threshold") {
  for (const double vn : {0.1, 0.3}) {
    const DemConfig cfg = flat_config(0.9);
    const double threshold = rolling_threshold(cfg, vn);
    CAPTURE(vn);
    const WallImpact below = drop(cfg, vn, 0.97 * threshold);
    const WallImpact above = drop(cfg, vn, 1.03 * threshold);
    CHECK(below.sticks == 1);
    CHECK(below.slip_min <= 0);
    CHECK(above.sticks == 0);
    CHECK(above.slip_min > 0);
    CHECK_NEAR(below.vt_after / below.vt_before, 5.0 / 7.0, 0.0, 0.02);
    CHECK_NEAR(above.vt_after / above.vt_before, 1.0 - 1.0 / (3.5 * 1.03), 1e-9, 0.0);
  }
}

// Energy: the wall's tangential force cannot give the sphere more tangential and rotational
// kinetic energy than it brought in (it had no spin). Measured out / in: at most 0.787 with the
// damped law, 0.972 elastic (e = 1, no damping); a law that capped the damped force and stored it
// in the spring gave 1.19 at 0.05 of the threshold and 1.44 at 0.02 here. Bound 1 + 1e-3
// (relative; the step's integration error is far below).
TEST_CASE("an oblique impact below the rolling threshold gains no tangential or rotational kinetic energy, damped or elastic") {
  const double vn = 0.3;
  for (const bool elastic : {false, true})
    for (const double share : {0.02, 0.05, 0.1, 0.2, 0.5, 0.9}) {
      DemConfig cfg = flat_config(0.9);
      if (elastic) cfg.e_wall = 1.0;
      const double vt = share * rolling_threshold(cfg, vn);
      World w(cfg);
      w.set_particles({{0, 0, 0.5 * cfg.length}});
      const WallImpact r = first_impact(w, cfg.radius(), vn, vt);
      const auto& p = w.particles();  // in free flight after the impact (no gravity)
      const double m = w.mass(), inertia = w.inertia_transverse();
      const double out = 0.5 * m * (p.vx[0] * p.vx[0] + p.vz[0] * p.vz[0]) +
                         0.5 * inertia * (p.wx[0] * p.wx[0] + p.wy[0] * p.wy[0] + p.wz[0] * p.wz[0]);
      const double in = 0.5 * m * vt * vt;
      CAPTURE(elastic);
      CAPTURE(share);
      CHECK(r.sticks == 1);
      CHECK(out / in <= 1.0 + 1e-3);
    }
}

TEST_CASE("a biconvex tablet sliding flat onto a plate loses mu P of the centre's v_t and records its axis angle") {
  // Axis tilted by 0.2 rad about z in the plane of the motion: the rim's lowest point lands
  // first; the motion stays in the x-y plane, so the friction keeps its direction.
  DemConfig cfg = flat_config(0.4);
  cfg.shape = TabletShape::Biconvex;
  World w(cfg);
  w.set_particles({{0, 0, 0.5 * cfg.length}});
  const double tilt = 0.2, vn = 0.3;
  w.set_orientation(0, axis_angle({0, 0, 1}, tilt) * axis_angle({1, 0, 0}, -0.5 * std::numbers::pi));
  const WallImpact r = first_impact(w, 0.5 * cfg.contact_diameter(), vn, 3.0);
  CHECK(r.sticks == 0);
  CHECK_NEAR(r.axis_angle, tilt, 1e-9, 0.0);
  CHECK_NEAR(r.vt_after - r.vt_before, -cfg.mu_wall * r.impulse_n, 1e-9, 0.0);
  CHECK(r.impulse_n > 0.5 * vn);
}

TEST_CASE("the wall-impact record of a vibrating bed does not depend on the thread count or on a checkpoint in between") {
  // The inserted bed falls onto the wall: many first landings within 25 ms.
  DemConfig cfg = testing::small_config(120);
  cfg.Fr = 3;
  cfg.settle = 0.005;
  cfg.t_end = 0.02;
  cfg.skip = 0;
  auto run = [&](int threads, bool resume) {
    DemConfig c = cfg;
    c.threads = threads;
    Simulation sim(c);
    WallImpacts rec(sim.world());
    sim.attach(&rec);
    sim.start();
    if (!resume) {
      sim.advance(sim.total_steps());
      return rec.impacts();
    }
    sim.advance(sim.total_steps() / 2);
    const std::string cp = sim.checkpoint();
    Simulation again(c);
    WallImpacts rec2(again.world());
    again.attach(&rec2);
    again.restore(cp);
    again.advance(again.total_steps());
    return rec2.impacts();
  };
  const auto one = run(1, false), two = run(2, false), resumed = run(1, true);
  REQUIRE(one.size() > 20);
  REQUIRE(two.size() == one.size());
  REQUIRE(resumed.size() == one.size());
  for (size_t k = 0; k < one.size(); ++k) {
    CHECK(std::memcmp(&one[k], &two[k], sizeof(WallImpact)) == 0);
    CHECK(std::memcmp(&one[k], &resumed[k], sizeof(WallImpact)) == 0);
  }
}

TEST_CASE("the centre's restitution is the v_n-weighted mean over the impacts that move into the "
          "wall and rebound") {
  // Hand sums: 0.4 + 0.1 + 0.001 after over 1.0 + 0.2 + 1e-4 before; the receding impact
  // (vn_before < 0) is left out, the grazing one (1e-4 -> 1e-3, ratio 10) weighs by its v_n, and
  // the one ended by the two-contact-time bound (still moving in: -0.3) is left out.
  std::vector<WallImpact> rs(5);
  const double before[] = {1.0, 0.2, 1e-4, -0.05, 0.5}, after[] = {0.4, 0.1, 1e-3, 0.02, -0.3};
  for (int k = 0; k < 5; ++k) {
    rs[k].vn_before = before[k];
    rs[k].vn_after = after[k];
  }
  rs[4].timed_out = 1;
  const WallImpactStats s = wall_impact_stats(rs, 0.9);
  CHECK(s.impacts == 5);
  CHECK(s.restitution_impacts == 3);
  CHECK_NEAR(s.restitution, (0.4 + 0.1 + 1e-3) / (1.0 + 0.2 + 1e-4), 1e-14, 0.0);
  // No impact into the wall: no restitution.
  rs.resize(1);
  rs[0].vn_before = -0.05;
  CHECK(std::isnan(wall_impact_stats(rs, 0.9).restitution));
}

TEST_CASE("the fitted impact law recovers mu_eff, the stick share and the kept fraction of synthetic records") {
  // Slipping records obey vt' = vt - 0.35 P +- 0.01 (alternating), sticking ones keep 0.6 vt.
  std::vector<WallImpact> rs;
  for (int k = 0; k < 40; ++k) {
    WallImpact r;
    r.vn_before = 0.2;
    r.vn_after = 0.1;
    r.impulse_n = 0.1 + 0.01 * k;
    r.vt_before = 0.5;
    r.vt_after = r.vt_before - 0.35 * r.impulse_n + (k % 2 ? 0.01 : -0.01);
    rs.push_back(r);
  }
  for (int k = 0; k < 10; ++k) {
    WallImpact r;
    r.vn_before = 0.2;
    r.vn_after = 0.1;
    r.impulse_n = 0.3;
    r.vt_before = 0.05 + 0.01 * k;
    r.vt_after = 0.6 * r.vt_before;
    r.sticks = 1;
    rs.push_back(r);
  }
  const WallImpactStats s = wall_impact_stats(rs, 0.9);
  CHECK(s.impacts == 50);
  CHECK(s.sticking == 10);
  CHECK(s.slipping == 40);
  CHECK_NEAR(s.stick_share, 0.2, 1e-12, 0.0);
  CHECK_NEAR(s.stick_share_se, std::sqrt(0.2 * 0.8 / 50), 1e-12, 0.0);
  CHECK_NEAR(s.restitution, 0.5, 1e-12, 0.0);
  CHECK_NEAR(s.stick_keep, 0.6, 1e-12, 0.0);
  // The +-0.01 noise alternates with k while P grows: its least-squares slope is small but not 0.
  double sp = 0, spp = 0;
  for (int k = 0; k < 40; ++k) {
    const double p = 0.1 + 0.01 * k;
    sp += (k % 2 ? 0.01 : -0.01) * p;
    spp += p * p;
  }
  CHECK_NEAR(s.mu_eff, 0.35 - sp / spp, 1e-12, 0.0);
  CHECK(s.mu_eff_se > 0);
  CHECK(s.mu_eff_se < 0.01);
  CHECK(s.fitted_rms < s.coulomb_rms);
}

TEST_CASE("the best point-mass coulomb mu of records that obey max(0, v_t - mu P) exactly is that mu, by P and by v_n") {
  // mu 0.35 with P = 1.5 v_n: the e = 0 point mass needs 0.525; half of the records stick.
  std::vector<WallImpact> rs;
  for (int k = 0; k < 60; ++k) {
    WallImpact r;
    r.vn_before = 0.05 + 0.01 * k;
    r.impulse_n = 1.5 * r.vn_before;
    r.vn_after = 0.5 * r.vn_before;
    r.vt_before = 0.02 + 0.005 * (k % 13) * (1 + k % 3);
    r.vt_after = std::max(0.0, r.vt_before - 0.35 * r.impulse_n);
    rs.push_back(r);
  }
  const WallImpactStats s = wall_impact_stats(rs, 0.9);
  CHECK_NEAR(s.mu_coulomb, 0.35, 0.0, 1e-6);
  CHECK_NEAR(s.mu_coulomb_rms, 0.0, 0.0, 1e-6);
  CHECK_NEAR(s.mu_coulomb_vn, 0.525, 0.0, 1e-6);
}

}
