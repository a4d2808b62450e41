// Two-body results of the contact law, run through the full World step (velocity Verlet,
// neighbour list, periodic boundary, walls) and compared with independent values.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "tests/dem_lite/dem_test_util.hpp"

using namespace vibrocoat::dem;
using namespace vibrocoat::dem::testing;

TEST_SUITE("dem_lite contact law") {

TEST_CASE("equal-volume sphere of the biconvex tablet is 9.424 mm (cylinder plus two caps)") {
  // V = pi 5.58^2 3.47 + 2 pi 1 (3 5.58^2 + 1) / 6 mm^3 = 438.29 mm^3 (hand calculation).
  const double v = std::numbers::pi * 5.58 * 5.58 * 3.47 + std::numbers::pi * (3 * 5.58 * 5.58 + 1) / 3;
  CHECK(v == doctest::Approx(438.293).epsilon(1e-5));
  CHECK(biconvex_equivalent_diameter() * 1e3 == doctest::Approx(9.42444).epsilon(1e-5));
}

TEST_CASE("tablet-tablet restitution equals 0.575 at the 0.2 m/s reference speed (across the periodic boundary)") {
  SUBCASE("fine step 5e-8 s") {
    CHECK(pair_impact(impact_config(5e-8), 0.2).restitution == doctest::Approx(0.575).epsilon(2e-3));
  }
  SUBCASE("default step 2e-6 s") {
    CHECK(pair_impact(impact_config(2e-6), 0.2).restitution == doctest::Approx(0.575).epsilon(1.5e-2));
  }
}

TEST_CASE("sphere-wall restitution equals 0.8 at the 0.2 m/s reference speed") {
  CHECK(wall_impact(impact_config(5e-8), 0.2).restitution == doctest::Approx(0.8).epsilon(2e-3));
  CHECK(wall_impact(impact_config(2e-6), 0.2).restitution == doctest::Approx(0.8).epsilon(1e-2));
  DemConfig plates = impact_config(5e-8);
  plates.wall = WallKind::Plates;
  CHECK(wall_impact(plates, 0.2).restitution == doctest::Approx(0.8).epsilon(2e-3));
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
    CHECK(pi.duration == doctest::Approx(t_pair).epsilon(5e-3));
    CHECK(pi.restitution == doctest::Approx(1.0).epsilon(1e-4));
    // Concave cylinder: R* = r R / (R - r).
    const double rs = r * cfg.R / (cfg.R - r);
    const double t_wall = 2.87 * std::pow(m * m / (rs * e_star * e_star * v), 0.2);
    CHECK(wall_impact(cfg, v).duration == doctest::Approx(t_wall).epsilon(5e-3));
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
  CHECK(overlap == doctest::Approx(expected).epsilon(1e-3));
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
      CHECK(moved == doctest::Approx(0.5 * acc * 0.01).epsilon(0.05));
    }
  }
}

TEST_CASE("the KK damping calibration reproduces its target for every restitution") {
  for (double e : {0.3, 0.575, 0.8, 0.95}) {
    const ContactLaw law = make_contact_law(1e9, 0.3, 2.4e-3, 2.6e-4, e, 0.2, 0, 0);
    CHECK(integrate_collision(law, 0.2, 8000).restitution == doctest::Approx(e).epsilon(1e-4));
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
  CHECK(p.vz[0] == doctest::Approx(5.0 / 7.0 * 0.2).epsilon(2e-3));
  // Rolling without slip: the contact point v + omega x (-r e_y) is at rest, so v_z = omega_x r.
  CHECK(p.vz[0] == doctest::Approx(p.wx[0] * cfg.radius()).epsilon(2e-3));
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
  CHECK(w.particles().vz[0] == doctest::Approx(v0 - decel * 0.1).epsilon(2e-3));
}

}  // TEST_SUITE
