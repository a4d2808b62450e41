// Biconvex tablets in the World: rigid-body rotation, resting and impacting on walls, energy,
// confinement, checkpoints, and thread-count independence (both shapes).
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <algorithm>
#include <numbers>

#include "dem_lite/biconvex_contact.hpp"
#include "dem_lite/rigid_body.hpp"
#include "dem_lite/vtk.hpp"
#include "tests/dem_lite/dem_test_util.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::dem;
using namespace vibrocoat::dem::testing;

namespace {

DemConfig biconvex(DemConfig c) {
  c.shape = TabletShape::Biconvex;
  return c;
}

/// The tablet's axis along world y (lying flat) or along world z (standing on its band).
const Quat kFlat = axis_angle({1, 0, 0}, -0.5 * std::numbers::pi);
const Quat kOnEdge{};

/// Hertz overlap of a static load F: (F / k_n)^(2/3), k_n = 4/3 E* sqrt(R*), E* for one material.
double hertz_static_overlap(const DemConfig& c, double load, double r_star) {
  const double e_star = c.young / (2.0 * (1.0 - c.poisson * c.poisson));
  return std::pow(load / (4.0 / 3.0 * e_star * std::sqrt(r_star)), 2.0 / 3.0);
}

/// A tablet at the bottom of the still plate drum (plate 0 is the plane y = -R), released at
/// height `h` above the plate with vertical velocity `vy`; returns the world after `steps`.
World on_plate(DemConfig cfg, const Quat& q, double h, double vy, long steps) {
  cfg.wall = WallKind::Plates;
  cfg.particles = 1;
  World w(cfg);
  w.set_particles({{cfg.R, -cfg.R + h, 0.5 * cfg.length}});
  w.set_orientation(0, q);
  w.particles().vy[0] = vy;
  w.prepare();
  for (long k = 0; k < steps; ++k) w.step();
  return w;
}

/// Restitution of a tablet hitting plate 0 at speed v (no gravity): outgoing / incoming speed.
double plate_restitution(const DemConfig& cfg, const Quat& q, double lowest, double v) {
  DemConfig c = cfg;
  c.wall = WallKind::Plates;
  c.particles = 1;
  World w(c);
  w.set_particles({{c.R, -c.R + lowest + 1e-6, 0.5 * c.length}});
  w.set_orientation(0, q);
  w.particles().vy[0] = -v;
  w.prepare();
  bool touched = false;
  for (long k = 0; k < 10000000L; ++k) {
    w.step();
    const bool in = w.pair_contacts() > 0;
    if (in) touched = true;
    else if (touched) break;
  }
  return w.particles().vy[0] / v;
}

}  // namespace

TEST_SUITE("dem_lite biconvex world") {

TEST_CASE("the per-step rotation's series sin and cos equal the library's to rounding (|angle| < 0.02)") {
  const Vec3 axis{0.6, 0.0, 0.8};
  for (double angle = -0.03; angle <= 0.03; angle += 1.37e-4) {
    const Quat a = step_axis_angle(axis, angle), b = axis_angle(axis, angle);
    CHECK_NEAR(a.w, b.w, 0.0, 2.3e-16);  // one ulp of cos near 1
    CHECK_NEAR(a.z, b.z, 4.5e-16, 1e-300);  // sin times the axis: two relative ulps
  }
}

TEST_CASE("a torque-free symmetric top precesses about L at |L| / I1 with energy, L and |q| conserved") {
  DemConfig cfg = biconvex(impact_config(1e-5));
  cfg.particles = 1;
  World w(cfg);
  w.set_particles({{cfg.R, 0, 0.5 * cfg.length}});  // the drum's centre: no contact
  const Quat q0 = axis_angle((1 / std::sqrt(2.0)) * Vec3{1, 1, 0}, 0.7);
  w.set_orientation(0, q0);
  w.set_angular_velocity(0, {3.0, -2.0, 40.0});
  w.prepare();
  const auto& p = w.particles();
  const Vec3 L{p.lx[0], p.ly[0], p.lz[0]};
  const double l = norm(L), i1 = w.inertia_transverse(), i3 = w.inertia_axial();
  const double e0 = w.energy().rotational;
  const Vec3 e3_0 = body_z(q0);
  const double spin0 = dot(L, e3_0) / i3;  // omega . e3 = L_3 / I3 is constant
  const long steps = 20000;                // 0.2 s, several precession periods
  for (long k = 0; k < steps; ++k) w.step();
  const double t = steps * cfg.dt;
  const Quat q = w.orientation(0);
  // Classical solution (Landau-Lifshitz I 33): e3 turns about the fixed L at |L| / I1.
  const Vec3 e3_ref = rotate(axis_angle((1 / l) * L, l * t / i1), e3_0);
  const Vec3 e3 = body_z(q);
  // The drift is the exact free flow, so only round-off accumulates (~1e-16 per step).
  for (int c = 0; c < 3; ++c) {
    const double a[3] = {e3.x, e3.y, e3.z}, b[3] = {e3_ref.x, e3_ref.y, e3_ref.z};
    CHECK_NEAR(a[c], b[c], 0.0, 1e-10);
  }
  CHECK_NEAR(norm(q), 1.0, 0.0, 1e-14);
  CHECK_NEAR(w.energy().rotational, e0, 1e-12, 0.0);
  CHECK_NEAR(norm(Vec3{p.lx[0], p.ly[0], p.lz[0]}), l, 1e-14, 0.0);
  const Vec3 wv{p.wx[0], p.wy[0], p.wz[0]};
  CHECK_NEAR(dot(wv, e3), spin0, 1e-12, 0.0);
  CHECK(std::fabs(l * t / i1) > 10.0);  // the test covers more than 1.5 precession turns
}

TEST_CASE("the axis form of the free-top step equals the quaternion form: energy, axis and omega agree to round-off over 20000 steps") {
  // The reference: the previous form of the step, omega = q (I^-1 (q* L q)) q* and the spin rate
  // from (q* L q)_z, written out here with quaternion rotations only.
  const BiconvexMass bm = biconvex_mass(BiconvexGeometry{}, 1210);
  const TopInertia in(bm.i_transverse, bm.i_axial);
  const auto omega_ref = [&](const Quat& q, const Vec3& L) {
    const Vec3 lb = rotate_inverse(q, L);
    return rotate(q, {lb.x * in.inv_transverse, lb.y * in.inv_transverse, lb.z * in.inv_axial});
  };
  const Vec3 L = bm.i_transverse * Vec3{3.0, -2.0, 0} + bm.i_axial * Vec3{0, 0, 40.0};
  const double dt = 2e-6;
  Quat qa = axis_angle((1 / std::sqrt(2.0)) * Vec3{1, 1, 0}, 0.7), qr = qa;
  const double e_ref0 = 0.5 * dot(L, omega_ref(qr, L));
  double worst_e = 0, worst_axis = 0, worst_w = 0;
  for (int k = 0; k < 20000; ++k) {
    qa = top_free_rotation(qa, body_z(qa), L, dt, in);
    // The reference step: the same precession, the spin angle from the body-frame L_z.
    const double spin = rotate_inverse(qr, L).z * (in.inv_axial - in.inv_transverse) * dt;
    const double kk = 0.5 * dt * in.inv_transverse, x2 = dot(L, L) * kk * kk;
    const double sc = kk * step_sinc(x2);
    qr = renormalized(Quat{step_cos(x2), sc * L.x, sc * L.y, sc * L.z} * qr *
                      step_axis_angle({0, 0, 1}, spin));
    const Vec3 wa = top_angular_velocity(body_z(qa), L, in), wr = omega_ref(qr, L);
    worst_e = std::fmax(worst_e, std::fabs(0.5 * dot(L, wa) / e_ref0 - 1));
    worst_axis = std::fmax(worst_axis, norm(body_z(qa) - body_z(qr)));
    worst_w = std::fmax(worst_w, norm(wa - wr) / norm(wr));
  }
  MESSAGE("axis form against quaternion form, 20000 steps: energy " << worst_e << ", axis "
          << worst_axis << ", omega " << worst_w);
  // Both are the exact free flow; they differ only in rounding (~1e-16 per step, a random walk).
  CHECK(worst_e < 1e-12);
  CHECK(worst_axis < 1e-12);
  CHECK(worst_w < 1e-12);
}

TEST_CASE("the curvature-scaled Kuwabara-Kono law keeps the calibrated restitution for every R*") {
  World w(biconvex(impact_config(2e-6)));
  const BiconvexGeometry g;
  for (double r_star : {0.5 * g.band_radius(), g.band_radius(), 0.5 * g.cap_radius(),
                        g.cap_radius(), 3.0 * g.cap_radius()}) {
    // The collision ODE integrated by RK4 (8000 steps: error < 1e-5) against the calibration
    // target; the bisection of make_contact_law is converged to < 1e-6.
    CHECK_NEAR(integrate_collision(w.law_at(w.tablet_law(), r_star), 0.2, 8000).restitution,
               0.575, 0.0, 1e-4);
    CHECK_NEAR(integrate_collision(w.law_at(w.wall_law(), r_star), 0.2, 8000).restitution, 0.8,
               0.0, 1e-4);
  }
}

TEST_CASE("face-on and edge-on impacts on a plate give the calibrated restitution") {
  const DemConfig cfg = biconvex(impact_config(1e-7));
  const BiconvexGeometry g;
  // Velocity Verlet with ~1000 steps per contact: the restitution error is below 1e-3.
  CHECK_NEAR(plate_restitution(cfg, kFlat, g.half_thickness(), 0.2), 0.8, 0.0, 2e-3);
  CHECK_NEAR(plate_restitution(cfg, kOnEdge, g.band_radius(), 0.2), 0.8, 0.0, 2e-3);
}

TEST_CASE("an elastic frictionless rim impact conserves energy and turns translation into spin") {
  DemConfig cfg = biconvex(impact_config(2e-7));
  cfg.e_wall = 1.0;
  cfg.mu_wall = 0.0;
  cfg.wall = WallKind::Plates;
  const BiconvexGeometry g;
  const double tilt = 0.5;  // rad: the lower rim point is the lowest point
  const Quat q = axis_angle({0, 0, 1}, tilt) * kFlat;
  const double lowest = g.band_radius() * std::sin(tilt) + g.band_half_thickness() * std::cos(tilt);
  World w(cfg);
  w.set_particles({{cfg.R, -cfg.R + lowest + 1e-6, 0.5 * cfg.length}});
  w.set_orientation(0, q);
  w.particles().vy[0] = -0.2;
  w.prepare();
  const double e0 = w.energy().total();
  bool touched = false;
  for (long k = 0; k < 10000000L; ++k) {
    w.step();
    if (w.pair_contacts() > 0) touched = true;
    else if (touched) break;
  }
  REQUIRE(touched);
  const Energy e = w.energy();
  MESSAGE("rotational share " << e.rotational / e.total());
  // Verlet with ~500 steps per contact: energy error O(dt^2), below 1e-5 of the energy.
  CHECK_NEAR(e.total(), e0, 1e-5, 0.0);
  CHECK(e.rotational > 0.05 * e0);  // the off-centre impulse spins the tablet
}

TEST_CASE("a tablet rests flat on a plate 2.735 mm less the Hertz overlap up, and balanced on its band") {
  DemConfig cfg = biconvex(impact_config(2e-6));
  cfg.g = 9.81;
  const BiconvexGeometry g;
  const double load = cfg.density * g.volume() * cfg.g;
  SUBCASE("flat: cap on plane, R* = R_c") {
    const double delta = hertz_static_overlap(cfg, load, g.cap_radius());
    const World w = on_plate(cfg, kFlat, g.half_thickness(), 0.0, 50000);  // 0.1 s
    const double h = w.particles().y[0] + cfg.R;
    // The oscillation has decayed below 1 % of delta (~1.5e-7 m) in 0.1 s (~160 periods).
    CHECK_NEAR(h, 2.735e-3 - delta, 0.0, 0.01 * delta);
    CHECK(delta > 1e-7);
    CHECK_NEAR(body_z(w.orientation(0)).y, 1.0, 0.0, 1e-9);
  }
  SUBCASE("on edge: band on plane, R* = r_b") {
    const double delta = hertz_static_overlap(cfg, load, g.band_radius());
    const World w = on_plate(cfg, kOnEdge, g.band_radius(), 0.0, 50000);
    const double h = w.particles().y[0] + cfg.R;
    CHECK_NEAR(h, g.band_radius() - delta, 0.0, 0.01 * delta);
    CHECK_NEAR(body_z(w.orientation(0)).z, 1.0, 0.0, 1e-9);  // still standing: no tipping torque
  }
}

TEST_CASE("biconvex energy is conserved with damping and friction off") {
  DemConfig cfg = biconvex(small_config(40));
  cfg.e_tablet = cfg.e_wall = 1.0;
  cfg.mu_tablet = cfg.mu_wall = 0.0;
  cfg.settle = 10.0;
  World w(cfg);
  w.insert();
  for (auto& v : w.particles().vy) v -= 0.5;
  w.prepare();
  const double e0 = w.energy().total();
  double worst = 0, ekin_max = 0;
  long contacts = 0;
  for (int k = 0; k < std::lround(0.06 / cfg.dt); ++k) {  // 0.06 s: the bed hits the wall and splashes
    w.step();
    if (k % std::lround(4e-4 / cfg.dt) == 0) {
      const Energy e = w.energy();
      worst = std::fmax(worst, std::fabs(e.total() - e0));
      ekin_max = std::fmax(ekin_max, e.kinetic);
      contacts += w.pair_contacts();
    }
  }
  MESSAGE("worst energy error " << worst << " J of max kinetic " << ekin_max << " J");
  CHECK(contacts > 50);
  // Not O(dt^2): the stiffness follows the contact's curvature (k_n ~ sqrt(R*)), which jumps
  // where the contact moves between features (cap, rim, band), so the law is not exactly a
  // potential force. Measured 6.2e-3 at dt 2e-6 and 6.6e-3 at 1e-6 (the single-feature rim
  // impact above conserves energy to 1e-5); the bound is twice that.
  CHECK(worst < 1.5e-2 * ekin_max);
}

TEST_CASE("no biconvex tablet leaves a vibrating drum at Fr 5") {
  DemConfig cfg = biconvex(small_config(40));
  cfg.Fr = 5;
  cfg.settle = 0.03;
  cfg.t_end = 0.04;
  Simulation sim(cfg);
  sim.start();
  const double worst = closest_wall_approach(sim, 500);
  // The centroid stays at least the tablet's smallest half-extent (minus overlaps) from the wall.
  CHECK(worst > 0.9 * BiconvexGeometry{}.half_thickness());
  CHECK(sim.world().stage_counts().contacts > 0);
}

TEST_CASE("one and two threads give bit-identical runs, for spheres and biconvex tablets, across re-balanced thread splits") {
  for (const bool bic : {false, true}) {
    CAPTURE(bic);
    DemConfig cfg = small_config(bic ? 40 : 120);
    if (bic) cfg = biconvex(cfg);
    cfg.settle = 0.02;
    cfg.t_end = 0.005;
    cfg.threads = 1;
    Simulation a(cfg);
    cfg.threads = 2;
    Simulation b(cfg);
    a.start();
    b.start();
    a.advance(a.total_steps());
    b.advance(b.total_steps());
    CHECK(a.world().stage_counts().bounding > 1000);  // pair-steps with touching bounding spheres
    CHECK(a.world().neighbors().builds() > 3);  // the threads' split changed at each build
    CHECK(a.checkpoint() == b.checkpoint());
  }
}

TEST_CASE("the cap-sphere stage never drops a contact: the run is the same with and without it, with fewer fine checks") {
  DemConfig cfg = biconvex(small_config(40));
  cfg.settle = 0.05;  // landed: the vibration, where the stages are counted, has contacts
  cfg.t_end = 0.005;
  Simulation with(cfg);
  cfg.cap_filter = false;
  Simulation without(cfg);
  with.start();
  without.start();
  with.advance(with.total_steps());
  without.advance(without.total_steps());
  CHECK(with.world().particles().x == without.world().particles().x);
  CHECK(with.world().particles().qw == without.world().particles().qw);
  const StageCounts a = with.world().stage_counts(), b = without.world().stage_counts();
  CHECK(a.contacts == b.contacts);
  CHECK(a.contacts > 0);
  CHECK(b.cap == b.bounding);
  CHECK(a.cap < b.cap);
  CHECK(a.fine == a.cap - a.separated);
  MESSAGE("fine checks with / without the cap stage: " << a.fine << " / " << b.fine);
}

TEST_CASE("the certified reuse (cap on cap, cap on rim) is exact: a bed settling then vibrating runs bit for bit as without it, on 1 and 2 threads and resumed, and reuses fine checks") {
  // The reference is the run without reuse (every contact a full check); equality is exact
  // (the whole checkpoint compared byte for byte).
  DemConfig cfg = biconvex(small_config(40));
  cfg.settle = 0.05;  // landed: the vibration, where the stages are counted, has contacts
  cfg.t_end = 0.005;
  Simulation with(cfg);
  cfg.threads = 2;
  Simulation with2(cfg);
  cfg.threads = 1;
  cfg.contact_reuse = false;
  Simulation without(cfg);
  for (Simulation* s : {&with, &with2, &without}) {
    s->start();
    s->advance(s->total_steps() / 2);
  }
  // A run resumed from the half-way checkpoint starts with no certificates.
  cfg.contact_reuse = true;
  Simulation resumed(cfg);
  resumed.restore(with.checkpoint());
  for (Simulation* s : {&with, &with2, &without, &resumed}) s->advance(s->total_steps());
  CHECK(with.checkpoint() == without.checkpoint());
  CHECK(with2.checkpoint() == without.checkpoint());
  CHECK(resumed.checkpoint() == without.checkpoint());
  const StageCounts a = with.world().stage_counts(), b = without.world().stage_counts();
  CHECK(a.contacts == b.contacts);
  CHECK(b.reused == 0);
  CHECK(a.reused > a.fine / 20);  // the reuse is exercised, not only allowed
  CHECK(with2.world().stage_counts().reused == a.reused);
  MESSAGE("fine checks reused: " << a.reused << " of " << a.fine);
}

TEST_CASE("in a settling then vibrating bed every pair the separating axes reject (last normal, centre line) has fine overlap <= 0") {
  // The World skips the fine check of such pairs; this is what keeps the skip exact: checked
  // against the fine detection itself on every listed pair of a vibrating bed, step after step.
  DemConfig cfg = biconvex(small_config(60));
  cfg.Fr = 4;
  cfg.settle = 0.05;
  cfg.t_end = 0.01;
  Simulation sim(cfg);
  sim.start();
  sim.advance(sim.world().settle_steps() - 10000);  // the tablets have landed
  const World& w = sim.world();
  const BiconvexGeometry& g = w.tablet();
  const TabletConstants tc(g);
  long rejected = 0, contacts = 0;
  for (int step = 0; step < 200; ++step) {  // the last 0.02 s at rest, then 0.01 s vibrating
    sim.advance(75);
    const auto& p = w.particles();
    const auto& off = w.neighbors().offsets();
    const auto& nbr = w.neighbors().partners();
    const auto& hist = w.neighbors().history();
    for (int i = 0; i < w.size(); ++i)
      for (int k = off[i]; k < off[i + 1]; ++k) {
        const int j = nbr[k];
        const Pose a{{p.x[i], p.y[i], p.z[i]}, w.orientation(i)};
        const Vec3 d{p.x[j] - p.x[i], p.y[j] - p.y[i], periodic_delta(p.z[j] - p.z[i], cfg.length)};
        const Pose b{a.x + d, w.orientation(j)};
        const Vec3 axis = hist[k].axis;
        const double overlap = biconvex_pair(g, a, b).overlap;
        contacts += overlap > 0;
        if ((dot(axis, axis) > 0 && biconvex_separated_along(tc, a, b, axis)) ||
            biconvex_separated_along(tc, a, b, (1.0 / norm(d)) * d)) {
          ++rejected;
          CHECK(overlap <= 0);
        }
      }
  }
  MESSAGE("pair-states rejected by a separating axis: " << rejected << ", in contact: " << contacts);
  CHECK(rejected > 1000);
  CHECK(contacts > 100);
}

TEST_CASE("biconvex checkpoint then resume equals the uninterrupted run bit for bit") {
  DemConfig cfg = biconvex(small_config(40));
  cfg.settle = 0.02;
  cfg.t_end = 0.006;
  Simulation full(cfg);
  full.start();
  full.advance(full.total_steps());
  Simulation first(cfg);
  first.start();
  first.advance(full.total_steps() / 2 + 17);
  Simulation resumed(cfg);
  resumed.restore(first.checkpoint());
  resumed.advance(resumed.total_steps());
  REQUIRE(resumed.done());
  CHECK(resumed.checkpoint() == full.checkpoint());
  CHECK(resumed.world().particles().qx == full.world().particles().qx);
  CHECK(full.world().particles().qx != first.world().particles().qx);  // orientations moved
}

TEST_CASE("the period-2 verdict rests on the bed's motion: alternating heights yes, period 1 no, short runs undecided") {
  const double T = 0.05;
  auto series = [&](double half_amp, double noise, int periods) {
    std::vector<CentroidSample> c;
    std::uint64_t r = 12345;
    for (int k = 0; k < periods * 32; ++k) {
      const double t = k * T / 32;
      r = r * 6364136223846793005ull + 1442695040888963407ull;
      const double u = static_cast<double>(r >> 11) * 0x1.0p-53 - 0.5;
      const double y = 1e-3 * std::sin(2 * std::numbers::pi * t / T) +
                       half_amp * std::sin(std::numbers::pi * t / T + 0.3) + noise * u;
      c.push_back({t, y, y});
    }
    return period2_verdict(subharmonic(c, T));
  };
  const Period2Verdict doubled = series(1e-3, 1e-5, 20);
  CHECK(doubled.decided);
  CHECK(doubled.doubled);
  const Period2Verdict single = series(0.0, 2e-4, 20);  // period 1 with noise
  CHECK(single.decided);
  CHECK_FALSE(single.doubled);
  const Period2Verdict short_run = series(1e-3, 1e-5, 6);
  CHECK_FALSE(short_run.decided);
  CHECK_FALSE(short_run.doubled);
}

TEST_CASE("the tablet mesh's vertices lie on the exact surface (band cylinder or a cap ball)") {
  DemConfig cfg = biconvex(impact_config(2e-6));
  World w(cfg);
  w.set_particles({{0.1, 0.01, 0.02}});
  const Quat q = axis_angle((1 / std::sqrt(3.0)) * Vec3{1, 1, 1}, 1.1);
  w.set_orientation(0, q);
  const std::string vtp = tablets_vtp(w, 12);
  const auto a = vtp.find("<Points>"), b = vtp.find("</Points>");
  std::istringstream in(vtp.substr(vtp.find("ascii\">", a) + 7, b - a));
  const BiconvexGeometry g;
  int count = 0;
  double worst = 0;
  for (Vec3 x; in >> x.x >> x.y >> x.z; ++count) {
    const Vec3 body = rotate_inverse(q, x - Vec3{0.1, 0.01, 0.02});
    const double rho = std::hypot(body.x, body.y), d = g.cap_centre_offset();
    // Inside all three sets, on the boundary of one: max of the three signed distances is 0.
    const double f = std::max({rho - g.band_radius(),
                               norm(body - Vec3{0, 0, -d}) - g.cap_radius(),
                               norm(body - Vec3{0, 0, d}) - g.cap_radius()});
    worst = std::max(worst, std::fabs(f));
  }
  CHECK(count == 6 * 12 + 2);
  CHECK(worst < 1e-9);  // %.9g of coordinates near 0.1 m rounds them by up to 5e-10 m
}

TEST_CASE("the fill fraction is the drum area below the surface of a flat layer of spheres") {
  DemConfig cfg = small_config(1);
  World w(cfg);
  const double r = cfg.radius(), y_top = -0.03;
  std::vector<Vec3> pos;
  for (double x = 0.06; x < 0.14; x += 2.2 * r) pos.push_back({x, y_top - r, 0.01});
  w.set_particles(pos);
  const BedPacking b = bed_packing(w);
  REQUIRE(b.measured);
  CHECK_NEAR(b.surface_height, y_top, 0.0, 1e-12);
  // Midpoint quadrature of the circle below y_top (200000 strips: error ~1e-10).
  const double R = cfg.R;
  const int m = 200000;
  double area = 0;
  for (int k = 0; k < m; ++k) {
    const double y = -R + (y_top + R) * (k + 0.5) / m;
    area += 2 * std::sqrt(R * R - y * y) * (y_top + R) / m;
  }
  CHECK_NEAR(b.fill_fraction, area / (std::numbers::pi * R * R), 1e-6, 0.0);
  CHECK_NEAR(b.solid_fraction, pos.size() * std::pow(cfg.diameter, 3) / 6.0 / (R * R * cfg.length),
             1e-12, 0.0);
}

}
