// Two-body results of the contact law, run through the full World step (velocity Verlet,
// neighbour list, periodic boundary, walls) and compared with independent values.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "tests/dem_lite/dem_test_util.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::dem;
using namespace vibrocoat::dem::testing;

TEST_SUITE("dem_lite contact law") {

TEST_CASE("equal-volume sphere of the biconvex tablet is 9.424 mm (cylinder plus two caps)") {
  // V = pi 5.58^2 3.47 + 2 pi 1 (3 5.58^2 + 1) / 6 mm^3 = 438.29 mm^3 (hand calculation).
  const double v = std::numbers::pi * 5.58 * 5.58 * 3.47 + std::numbers::pi * (3 * 5.58 * 5.58 + 1) / 3;
  // The references are rounded to 6 digits: half a unit in the last place.
  CHECK_NEAR(v, 438.293, 2e-6, 0.0);
  CHECK_NEAR(biconvex_equivalent_diameter() * 1e3, 9.42444, 1e-6, 0.0);
}

TEST_CASE("tablet-tablet restitution equals 0.575 at the 0.2 m/s reference speed (across the periodic boundary)") {
  SUBCASE("fine step 5e-8 s") {
    // Verlet with velocity-dependent damping: error ~ dt / t_contact = 4e-4; 5x margin.
    CHECK_NEAR(pair_impact(impact_config(5e-8), 0.2).restitution, 0.575, 2e-3, 0.0);
  }
  SUBCASE("default step 2e-6 s") {
    // dt / t_contact = 1.5e-2 at the default step: first-order error of that size.
    CHECK_NEAR(pair_impact(impact_config(2e-6), 0.2).restitution, 0.575, 1.5e-2, 0.0);
  }
}

TEST_CASE("sphere-wall restitution equals 0.8 at the 0.2 m/s reference speed") {
  // As for the pair: ~ dt / t_contact (4e-4 at 5e-8 s, 1e-2 at 2e-6 s).
  CHECK_NEAR(wall_impact(impact_config(5e-8), 0.2).restitution, 0.8, 2e-3, 0.0);
  CHECK_NEAR(wall_impact(impact_config(2e-6), 0.2).restitution, 0.8, 1e-2, 0.0);
  DemConfig plates = impact_config(5e-8);
  plates.wall = WallKind::Plates;
  CHECK_NEAR(wall_impact(plates, 0.2).restitution, 0.8, 2e-3, 0.0);
}

TEST_CASE("Kuwabara-Kono restitution falls monotonically with impact speed") {
  const DemConfig cfg = impact_config(2e-7);
  double prev_pair = 1.0, prev_wall = 1.0;
  for (double v : {0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0}) {
    const double ep = pair_impact(cfg, v).restitution, ew = wall_impact(cfg, v).restitution;
    CAPTURE(v);
    CHECK(ep < prev_pair);
    CHECK(ew < prev_wall);
    CHECK(ep > 0);
    prev_pair = ep;
    prev_wall = ew;
  }
}

TEST_CASE("elastic contact duration equals Hertz 2.87 (m*^2 / (R* E*^2 v))^(1/5)") {
  DemConfig cfg = impact_config(5e-8);
  cfg.e_tablet = 1.0;
  cfg.e_wall = 1.0;
  const double m = cfg.mass(), r = cfg.radius();
  const double e_star = cfg.young / (2 * (1 - cfg.poisson * cfg.poisson));
  for (double v : {0.05, 0.5, 2.0}) {
    CAPTURE(v);
    const double t_pair = 2.87 * std::pow((m / 2) * (m / 2) / ((r / 2) * e_star * e_star * v), 0.2);
    const Impact pi = pair_impact(cfg, v);
    // 2.87 is Hertz's 2.8683 rounded (6e-4) and the duration is resolved to one step (dt / t_c
    // <= 1e-3): rel 2e-3. The elastic restitution errs by O((dt / t_c)^2): rel 1e-4.
    CHECK_NEAR(pi.duration, t_pair, 2e-3, 0.0);
    CHECK_NEAR(pi.restitution, 1.0, 1e-4, 0.0);
    // Concave cylinder: R* = r R / (R - r).
    const double rs = r * cfg.R / (cfg.R - r);
    const double t_wall = 2.87 * std::pow(m * m / (rs * e_star * e_star * v), 0.2);
    CHECK_NEAR(wall_impact(cfg, v).duration, t_wall, 2e-3, 0.0);
  }
}

TEST_CASE("a sphere resting on the drum bottom has the Hertz overlap (m g / k_n)^(2/3)") {
  DemConfig cfg = impact_config(2e-6);
  cfg.g = 9.81;
  cfg.particles = 1;
  World w(cfg);
  const double r = cfg.radius(), R = cfg.R;
  w.set_particles({{R, -R + r, 0.01}});
  w.prepare();
  for (int k = 0; k < 100000; ++k) w.step();  // 0.2 s: the bounce dies out
  const double e_star = cfg.young / (2 * (1 - cfg.poisson * cfg.poisson));
  const double kn = 4.0 / 3.0 * e_star * std::sqrt(r * R / (R - r));
  const double expected = std::pow(cfg.mass() * cfg.g / kn, 2.0 / 3.0);
  const auto& p = w.particles();
  const double overlap = r - w.wall().distance({p.x[0], p.y[0], p.z[0]}, w.drum());
  // Static equilibrium (exact in Verlet); the residual bounce (|v_y| < 1e-5 m/s) moves the
  // centre by less than 1e-3 of the 0.2 um overlap.
  CHECK_NEAR(overlap, expected, 1e-3, 0.0);
  CHECK(std::fabs(p.vy[0]) < 1e-5);
}

TEST_CASE("a non-rotating sphere on a tilted plate holds below atan(mu) and slides above") {
  // Plate 6 of 96 is a plane tilted by 22.5 degrees; friction puts atan(mu) 1.5 degrees to
  // either side of it.
  const double tilt = 6 * 2 * std::numbers::pi / 96;
  for (double margin_deg : {1.5, -1.5}) {
    CAPTURE(margin_deg);
    DemConfig cfg = impact_config(2e-6);
    cfg.g = 9.81;
    cfg.particles = 1;
    cfg.wall = WallKind::Plates;
    cfg.rotation = false;
    cfg.mu_wall = std::tan(tilt + margin_deg * std::numbers::pi / 180);
    World w(cfg);
    const double r = cfg.radius(), R = cfg.R;
    const double e_star = cfg.young / (2 * (1 - cfg.poisson * cfg.poisson));
    const double kn = 4.0 / 3.0 * e_star * std::sqrt(r);
    const double overlap = std::pow(cfg.mass() * cfg.g * std::cos(tilt) / kn, 2.0 / 3.0);
    const double h = r - overlap;  // centre height above the plate
    const Vec3 foot{R + R * std::sin(tilt), -R * std::cos(tilt), 0.02};
    const Vec3 start = foot + h * Vec3{-std::sin(tilt), std::cos(tilt), 0};
    w.set_particles({start});
    w.prepare();
    for (int k = 0; k < 50000; ++k) w.step();  // 0.1 s
    const auto& p = w.particles();
    const double moved = std::hypot(p.x[0] - start.x, p.y[0] - start.y);
    if (margin_deg > 0) CHECK(moved < 1e-5);
    else {
      // Sliding: (g sin a - mu g cos a) t^2 / 2 = 1.4 mm in 0.1 s.
      const double acc = cfg.g * (std::sin(tilt) - cfg.mu_wall * std::cos(tilt));
      // The Mindlin spring starts unloaded: until it reaches mu F_n the sphere oscillates on it
      // (k_t = 8 G* sqrt(r delta), G* = G / (2 (2 - nu))) and keeps up to v* = F / sqrt(k_t m),
      // F = m g sin(tilt), when it slips: at most v* 0.1 s of extra slide (~4e-5 m); 1e-2 rel
      // for the rest.
      const double shear = cfg.young / (2 * (1 + cfg.poisson)) / (2 * (2 - cfg.poisson));
      const double kt = 8 * shear * std::sqrt(r * overlap);
      const double v_star = cfg.mass() * cfg.g * std::sin(tilt) / std::sqrt(kt * cfg.mass());
      CHECK_NEAR(moved, 0.5 * acc * 0.01, 1e-2, v_star * 0.1);
    }
  }
}

TEST_CASE("the KK damping calibration reproduces its target for every restitution") {
  for (double e : {0.3, 0.575, 0.8, 0.95}) {
    const ContactLaw law = make_contact_law(1e9, 0.3, 2.4e-3, 2.6e-4, e, 0.2, 0, 0);
    // The calibration root-finds with this same 8000-step integration: only its tolerance.
    CHECK_NEAR(integrate_collision(law, 0.2, 8000).restitution, e, 1e-4, 0.0);
  }
}

}  // TEST_SUITE

TEST_SUITE("dem_lite rolling") {

// A sphere on the bottom plate (plate 0 of the polygon wall is the plane y = -R), moving along
// the periodic axis z so that it never leaves the plate.
World sphere_on_bottom_plate(DemConfig cfg, double vz) {
  cfg.g = 9.81;
  cfg.particles = 1;
  cfg.wall = WallKind::Plates;
  World w(cfg);
  const double r = cfg.radius();
  const double kn = 4.0 / 3.0 * cfg.young / (2 * (1 - cfg.poisson * cfg.poisson)) * std::sqrt(r);
  const double overlap = std::pow(cfg.mass() * cfg.g / kn, 2.0 / 3.0);
  w.set_particles({{cfg.R, -cfg.R + r - overlap, 0.01}});
  w.particles().vz = {vz};
  return w;
}

TEST_CASE("a sphere launched sliding without spin ends up rolling at 5/7 of its speed") {
  DemConfig cfg = impact_config(2e-6);
  cfg.mu_wall = 0.3;
  World w = sphere_on_bottom_plate(cfg, 0.2);
  w.prepare();
  for (int k = 0; k < 50000; ++k) w.step();  // slip ends after 2 v0 / (7 mu g) = 19 ms
  const auto& p = w.particles();
  // Slip ends by the Mindlin spring, whose residual oscillation is of order mu g dt / v: 2e-3.
  CHECK_NEAR(p.vz[0], 5.0 / 7.0 * 0.2, 2e-3, 0.0);
  // Rolling without slip: the contact point v + omega x (-r e_y) is at rest, so v_z = omega_x r.
  CHECK_NEAR(p.vz[0], p.wx[0] * cfg.radius(), 2e-3, 0.0);
}

TEST_CASE("rolling resistance decelerates a rolling sphere at mu_r g / (1 + 2/5)") {
  DemConfig cfg = impact_config(2e-6);
  cfg.mu_wall = 0.5;
  cfg.rolling_resistance = 0.05;
  cfg.g = 9.81;
  const double v0 = 0.2;
  World w = sphere_on_bottom_plate(cfg, v0);
  w.particles().wx = {v0 / cfg.radius()};  // already rolling
  w.prepare();
  for (int k = 0; k < 50000; ++k) w.step();  // 0.1 s
  const double decel = cfg.rolling_resistance * cfg.g / 1.4;
  // Constant resisting torque, integrated exactly by Verlet; the spring transient: 2e-3.
  CHECK_NEAR(w.particles().vz[0], v0 - decel * 0.1, 2e-3, 0.0);
}

}  // TEST_SUITE
