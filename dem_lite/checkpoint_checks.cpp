#include "dem_lite/checkpoint_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace vibrocoat::dem {
namespace {

[[noreturn]] void inconsistent(const std::string& what) {
  throw std::runtime_error("checkpoint is inconsistent: " + what);
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

void check_restored_particles(const DemConfig& cfg, int n, std::int64_t step,
                              const ParticleArrays& p) {
  if (n != cfg.particles)
    inconsistent(fmt::format("it holds {} particles, the scene has {}", n, cfg.particles));
  if (step < 0) inconsistent(fmt::format("step count {} is negative", step));
  const std::array<std::pair<const char*, const std::vector<double>*>, 25> fields{{
      {"x", &p.x}, {"y", &p.y}, {"z", &p.z}, {"vx", &p.vx}, {"vy", &p.vy}, {"vz", &p.vz},
      {"wx", &p.wx}, {"wy", &p.wy}, {"wz", &p.wz}, {"fx", &p.fx}, {"fy", &p.fy}, {"fz", &p.fz},
      {"tx", &p.tx}, {"ty", &p.ty}, {"tz", &p.tz}, {"x0", &p.x0}, {"y0", &p.y0}, {"z0", &p.z0},
      {"qw", &p.qw}, {"qx", &p.qx}, {"qy", &p.qy}, {"qz", &p.qz}, {"lx", &p.lx}, {"ly", &p.ly},
      {"lz", &p.lz}}};
  for (const auto& [name, v] : fields) {
    if (static_cast<long long>(v->size()) != n)
      inconsistent(fmt::format("particle field {} has {} values for {} particles", name,
                               v->size(), n));
    for (int i = 0; i < n; ++i)
      if (!std::isfinite((*v)[i]))
        inconsistent(fmt::format("particle {} has {} = {}", i, name, (*v)[i]));
  }
  // Speeds, and the speed change a stored force gives in one step, below kMaxRestoredSpeed: a
  // tablet beyond it would leave any drum within the run (and overflow the grid's cell index).
  const double kick = cfg.dt / cfg.mass();
  for (int i = 0; i < n; ++i) {
    const double speed = std::hypot(p.vx[i], p.vy[i], p.vz[i]);
    const double dv = kick * std::hypot(p.fx[i], p.fy[i], p.fz[i]);
    if (!(speed <= kMaxRestoredSpeed) || !(dv <= kMaxRestoredSpeed))
      inconsistent(fmt::format("particle {} moves at {} m/s, or its force changes that by {} m/s "
                               "in a step (at most {} m/s)", i, speed, dv, kMaxRestoredSpeed));
  }
  // x and y within kMaxReachRadii drum radii of the drum's centre: the neighbour grid's cell
  // index of a position must fit an int (a checkpoint of a run that lost a tablet through the
  // wall still restores; one with 1e300 m does not).
  const double reach = kMaxReachRadii * cfg.R + cfg.amplitude();
  for (int i = 0; i < n; ++i) {
    for (const auto& [name, v, centre] : {std::tuple{"x", p.x[i], cfg.R}, {"y", p.y[i], 0.0},
                                          {"x0", p.x0[i], cfg.R}, {"y0", p.y0[i], 0.0}})
      if (std::fabs(v - centre) > reach)
        inconsistent(fmt::format("particle {} has {} = {} m, more than {} drum radii from the "
                                 "drum", i, name, v, kMaxReachRadii));
    for (const auto& [name, z] : {std::pair{"z", p.z[i]}, {"z0", p.z0[i]}})
      if (z < 0 || z > cfg.length)
        inconsistent(fmt::format("particle {} has {} = {} outside the periodic length [0, {}]", i,
                                 name, z, cfg.length));
    const double q2 = p.qw[i] * p.qw[i] + p.qx[i] * p.qx[i] + p.qy[i] * p.qy[i] + p.qz[i] * p.qz[i];
    if (!(std::fabs(std::sqrt(q2) - 1.0) <= 1e-6))
      inconsistent(fmt::format("particle {} has an orientation of norm {} (not a unit quaternion)",
                               i, std::sqrt(q2)));
  }
}

void check_restored_contacts(int n, const std::vector<std::int32_t>& offsets,
                             const std::vector<std::int32_t>& partners,
                             const std::vector<PairHistory>& history,
                             const std::vector<std::array<WallSlot, Wall::kMaxHits>>& wall_slots,
                             std::int64_t wall_ids) {
  if (static_cast<long long>(offsets.size()) != static_cast<long long>(n) + 1)
    inconsistent(fmt::format("neighbour list has {} offsets for {} particles (needs {})",
                             offsets.size(), n, n + 1));
  if (offsets[0] != 0) inconsistent(fmt::format("neighbour list starts at {}, not 0", offsets[0]));
  if (static_cast<size_t>(offsets[n]) != partners.size() || offsets[n] < 0)
    inconsistent(fmt::format("neighbour list ends at {} but holds {} partners", offsets[n],
                             partners.size()));
  if (history.size() != partners.size())
    inconsistent(fmt::format("{} pair histories for {} listed pairs", history.size(),
                             partners.size()));
  // All offsets first: a later one out of order must not let an earlier range read past the end.
  for (int i = 0; i < n; ++i)
    if (offsets[i + 1] < offsets[i])
      inconsistent(fmt::format("neighbour list offsets decrease at particle {} ({} then {})", i,
                               offsets[i], offsets[i + 1]));
  for (int i = 0; i < n; ++i) {
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
      const int j = partners[k];
      if (j <= i || j >= n || (k > offsets[i] && j <= partners[k - 1]))
        inconsistent(fmt::format("partner {} of particle {} is not in increasing order within "
                                 "({}, {})", j, i, i, n));
      if (!finite(history[k].spring) || !finite(history[k].axis))
        inconsistent(fmt::format("pair ({}, {}) has a non-finite contact history", i, j));
    }
  }
  if (static_cast<long long>(wall_slots.size()) != n)
    inconsistent(fmt::format("{} wall-contact sets for {} particles", wall_slots.size(), n));
  for (int i = 0; i < n; ++i)
    for (const WallSlot& s : wall_slots[i]) {
      if (s.id < -1 || s.id >= wall_ids)
        inconsistent(fmt::format("particle {} has a wall contact with wall {} (walls 0..{})", i,
                                 s.id, wall_ids - 1));
      if (!finite(s.spring))
        inconsistent(fmt::format("particle {} has a non-finite wall spring", i));
    }
}

}  // namespace vibrocoat::dem
