// Helpers shared by the dem_lite tests: small scenes and two-body impacts run through the World.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem_lite/simulation.hpp"
#include "dem_lite/world.hpp"

namespace vibrocoat::dem::testing {

/// A small, fast scene (the physics of the default one, fewer tablets, short times).
inline DemConfig small_config(int particles = 100) {
  DemConfig c;
  c.particles = particles;
  c.settle = 0.02;
  c.t_end = 0.05;
  c.skip = 0.0;
  c.threads = 1;
  return c;
}

/// A still drum (the vibration never starts within the test) with almost no gravity.
inline DemConfig impact_config(double dt) {
  DemConfig c;
  c.particles = 2;
  c.g = 1e-12;
  c.dt = dt;
  c.settle = 1e3;
  c.threads = 1;
  return c;
}

struct Impact {
  double restitution = 0, duration = 0, approach_speed = 0;
};

/// Two spheres approaching head-on at relative speed v along z, through the periodic boundary.
inline Impact pair_impact(const DemConfig& cfg, double v) {
  World w(cfg);
  const double r = cfg.radius(), L = cfg.length, gap = 1e-5;
  w.set_particles({{cfg.R, 0, L - r - 0.5 * gap}, {cfg.R, 0, r + 0.5 * gap}});
  w.particles().vz = {0.5 * v, -0.5 * v};
  w.prepare();
  long in_contact = 0;
  for (long k = 0; k < 100000000L; ++k) {
    w.step();
    const auto& p = w.particles();
    const double dz = periodic_delta(p.z[0] - p.z[1], L);
    if (std::fabs(dz) < 2 * r) ++in_contact;
    else if (in_contact > 0) break;
  }
  const auto& p = w.particles();
  return {(p.vz[1] - p.vz[0]) / v, static_cast<double>(in_contact) * cfg.dt, v};
}

/// A sphere falling (without gravity) onto the bottom of the drum's wall at speed v.
inline Impact wall_impact(const DemConfig& cfg, double v) {
  World w(cfg);
  const double r = cfg.radius(), gap = 1e-5;
  w.set_particles({{cfg.R, -cfg.R + r + gap, 0.5 * cfg.length}});
  w.particles().vy = {-v};
  w.prepare();
  long in_contact = 0;
  for (long k = 0; k < 100000000L; ++k) {
    w.step();
    const auto& p = w.particles();
    if (w.wall().distance({p.x[0], p.y[0], p.z[0]}, w.drum()) < r) ++in_contact;
    else if (in_contact > 0) break;
  }
  return {w.particles().vy[0] / v, static_cast<double>(in_contact) * cfg.dt, v};
}

/// Runs `sim` to its end in chunks of `chunk` steps and returns the smallest signed distance from
/// any particle centre to the wall seen after a chunk (> 0 inside the drum; NaN if one was not
/// finite).
inline double closest_wall_approach(Simulation& sim, std::int64_t chunk) {
  double closest = INFINITY;
  while (!sim.done()) {
    sim.advance(chunk);
    const World& w = sim.world();
    const auto& p = w.particles();
    for (int i = 0; i < w.size(); ++i) {
      const double d = w.wall().distance({p.x[i], p.y[i], p.z[i]}, w.drum());
      closest = std::isfinite(d) ? std::fmin(closest, d) : NAN;
      if (std::isnan(closest)) return closest;
    }
  }
  return closest;
}

}  // namespace vibrocoat::dem::testing
