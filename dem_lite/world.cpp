#include "dem_lite/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "dem_lite/binary_io.hpp"

namespace vibrocoat::dem {
namespace {

/// splitmix64: a portable seeded generator (std distributions differ between libraries).
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {  // [lo, hi)
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
};

/// Keeps the tangential spring in the current tangent plane with its length (the contact
/// frame turns with the normal).
inline Vec3 project_spring(const Vec3& s, const Vec3& n) {
  const double len2 = dot(s, s);
  if (len2 == 0) return s;
  Vec3 p = s - dot(s, n) * n;
  const double plen2 = dot(p, p);
  if (plen2 == 0) return p;
  return std::sqrt(len2 / plen2) * p;
}

// std::fmax is a library call without -ffast-math; the inputs here are never NaN.
inline double faster_max(double a, double b) { return a > b ? a : b; }

struct ContactOut {
  Vec3 force;   // on the first body, at the contact
  Vec3 torque;  // on the first body (the same torque acts on the second for pairs)
  Vec3 roll;    // rolling-resistance torque on the first body (minus on the second)
};

/// The contact law applied to one contact: geometry (normal n toward body 1, overlap, relative
/// velocity of the contact points v_rel = v1 - v2 and relative spin) in, forces out; updates the
/// spring. `lever` is the distance from body 1's centre to the contact point.
inline ContactOut apply_law(const ContactLaw& law, double eta_coeff, const Vec3& n,
                            double overlap, const Vec3& v_rel, const Vec3& w_rel, double lever,
                            double dt, double inertia_eff, Vec3& spring) {
  ContactOut out;
  const double vn = dot(v_rel, n);
  const double sd = std::sqrt(overlap);
  const double fn = law.normal_force_sqrt(overlap, sd, -vn);
  Vec3 ft{};
  if (law.mu > 0) {
    const Vec3 vt = v_rel - vn * n;
    spring = project_spring(spring, n);
    spring += dt * vt;
    const double kt = law.kt_coeff * sd;
    const double eta = eta_coeff * std::sqrt(sd);
    ft = -kt * spring - eta * vt;
    const double ft2 = dot(ft, ft), cap = law.mu * fn;
    if (ft2 > cap * cap) {
      ft = (cap / std::sqrt(ft2)) * ft;
      spring = (-1.0 / kt) * ft;  // the slider: the spring carries exactly the Coulomb force
    }
    out.torque = -lever * cross(n, ft);
  }
  out.force = fn * n + ft;
  if (law.mu_roll > 0) {
    const double wr = norm(w_rel);
    if (wr > 0) {
      // Constant rolling torque, capped so that one step cannot reverse the relative spin.
      const double m = std::fmin(law.mu_roll * law.r_eff * fn, inertia_eff * wr / dt);
      out.roll = (-m / wr) * w_rel;
    }
  }
  return out;
}

}  // namespace

void ParticleArrays::resize(int n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &x0,
                  &y0, &z0})
    v->assign(n, 0.0);
}

World::World(const DemConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  wall_ = make_wall(cfg_);
  threads_ = cfg_.threads > 0 ? cfg_.threads : omp_get_max_threads();
  radius_ = cfg_.radius();
  mass_ = cfg_.mass();
  inertia_ = 0.4 * mass_ * radius_ * radius_;
  tablet_law_ = make_contact_law(cfg_.young, cfg_.poisson, 0.5 * radius_, 0.5 * mass_,
                                 cfg_.e_tablet, cfg_.e_ref_speed, cfg_.mu_tablet,
                                 cfg_.rolling_resistance);
  wall_law_ = make_contact_law(cfg_.young, cfg_.poisson, wall_->contact_radius(radius_), mass_,
                               cfg_.e_wall, cfg_.e_ref_speed, cfg_.mu_wall,
                               cfg_.rolling_resistance);
  settle_steps_ = std::llround(cfg_.settle / cfg_.dt);
  const double a = cfg_.amplitude(), margin = 2.0 * cfg_.diameter;
  NeighborBox box{-a - margin, 2.0 * cfg_.R + a + margin, -cfg_.R - a - margin,
                  cfg_.R + a + margin, cfg_.length};
  nbl_.configure(box, cfg_.diameter * (1.0 + cfg_.skin), threads_);
  thread_buf_.resize(threads_);
  thread_vmax_.assign(threads_, 0.0);
  thread_contacts_.assign(threads_, 0);
  thread_moved_.assign(threads_, 0);
}

void World::set_particles(const std::vector<Vec3>& positions) {
  n_ = static_cast<int>(positions.size());
  p_.resize(n_);
  wall_slots_.assign(n_, {});
  for (int i = 0; i < n_; ++i) {
    p_.x[i] = positions[i].x;
    p_.y[i] = positions[i].y;
    p_.z[i] = positions[i].z - cfg_.length * std::floor(positions[i].z / cfg_.length);
  }
  for (auto& b : thread_buf_) b.assign(6 * static_cast<size_t>(n_), 0.0);
}

void World::insert() {
  const double d = cfg_.diameter, r = radius_;
  const double s = 1.08 * d;  // lattice spacing in the cross-section
  const int nz = std::max(1, static_cast<int>(cfg_.length / (1.02 * d)));
  const double sz = cfg_.length / nz;
  const double reach = cfg_.R - r - 0.1 * d;  // keep clear of the wall (and the plates' flats)
  std::vector<std::tuple<double, double, double>> sites;  // (y, x, z)
  const int m = static_cast<int>(cfg_.R / s) + 2;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = -m; iy <= m; ++iy)
      for (int ix = -m; ix <= m; ++ix) {
        const double px = cfg_.R + (ix + 0.5 * (iz % 2)) * s, py = (iy + 0.5 * (iz % 2)) * s;
        if (std::hypot(px - cfg_.R, py) < reach - 0.05 * d)
          sites.emplace_back(py, px, (iz + 0.5) * sz);
      }
  if (static_cast<int>(sites.size()) < cfg_.particles)
    throw ConfigError("particles", "key 'particles': value '" + std::to_string(cfg_.particles) +
                      "' is not allowed (allowed: at most " + std::to_string(sites.size()) +
                      " fit the insertion lattice of this drum)");
  std::sort(sites.begin(), sites.end());
  SplitMix rng{cfg_.seed};
  std::vector<Vec3> pos(cfg_.particles);
  for (int i = 0; i < cfg_.particles; ++i) {
    const auto [py, px, pz] = sites[i];
    pos[i] = {px + rng.uniform(-0.03, 0.03) * d, py + rng.uniform(-0.03, 0.03) * d,
              pz + rng.uniform(-0.005, 0.005) * d};
  }
  set_particles(pos);
  for (int i = 0; i < n_; ++i) {
    p_.vx[i] = rng.uniform(-0.05, 0.05);
    p_.vy[i] = rng.uniform(-0.05, 0.05);
    p_.vz[i] = rng.uniform(-0.05, 0.05);
  }
  prepare();
}

void World::prepare() {
  for (int i = 0; i < n_; ++i) {
    p_.x0[i] = p_.x[i];
    p_.y0[i] = p_.y[i];
    p_.z0[i] = p_.z[i];
  }
  nbl_.build(p_.x.data(), p_.y.data(), p_.z.data(), n_);
#pragma omp parallel num_threads(threads_)
  forces_in_region(step_);
}

void World::step() { advance(1); }

// The steps run inside one parallel region with two barriers per step: after the drift (the
// pair loop reads every position) and after the pair loop (the gather reads every thread's
// buffer). The gather, the closing half kick and the next step's half kick + drift are loops with
// the same static partition, so a thread only touches the particles it wrote itself in between.
// The rebuild decision is the OR of per-thread flags read after the drift barrier; a thread
// writes its flag again only in the next drift, after the pair-loop barrier, when every thread
// has read it.
void World::advance(std::int64_t steps) {
  if (steps <= 0) return;
  const double dt = cfg_.dt, h = 0.5 * dt;
  const double im = 1.0 / mass_, ii = cfg_.rotation ? 1.0 / inertia_ : 0.0;
  const double length = cfg_.length;
  const double limit = 0.5 * cfg_.skin * cfg_.diameter, limit2 = limit * limit;
  auto& p = p_;
  const int n = n_;
  const std::int64_t first = step_;
  auto half_kick = [&p, h, im, ii](int i) {
    p.vx[i] += h * im * p.fx[i];
    p.vy[i] += h * im * p.fy[i];
    p.vz[i] += h * im * p.fz[i];
    p.wx[i] += h * ii * p.tx[i];
    p.wy[i] += h * ii * p.ty[i];
    p.wz[i] += h * ii * p.tz[i];
  };
#pragma omp parallel num_threads(threads_)
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    for (std::int64_t s = 1; s <= steps; ++s) {
      bool moved = false;
#pragma omp for schedule(static) nowait
      for (int i = 0; i < n; ++i) {
        half_kick(i);
        p.x[i] += dt * p.vx[i];
        p.y[i] += dt * p.vy[i];
        double z = p.z[i] + dt * p.vz[i];
        if (z >= length) z -= length;
        else if (z < 0) z += length;
        p.z[i] = z;
        // Neighbour update test: moved more than skin / 2 since the last build.
        const double dx = p.x[i] - p.x0[i], dy = p.y[i] - p.y0[i];
        const double dz = periodic_delta(z - p.z0[i], length);
        moved = moved || (dx * dx + dy * dy + dz * dz > limit2);
      }
      thread_moved_[t] = moved ? 1 : 0;
#pragma omp barrier
      bool rebuild = false;
      for (int q = 0; q < team; ++q) rebuild = rebuild || thread_moved_[q];
      if (rebuild) {
#pragma omp single
        {
          for (int i = 0; i < n; ++i) {
            p.x0[i] = p.x[i];
            p.y0[i] = p.y[i];
            p.z0[i] = p.z[i];
          }
          nbl_.build(p.x.data(), p.y.data(), p.z.data(), n);
        }
      }
      forces_in_region(first + s);
#pragma omp for schedule(static) nowait
      for (int i = 0; i < n; ++i) half_kick(i);
    }
  }
  step_ = first + steps;
}

// Called by every thread of a parallel region (orphaned work-sharing loops), for the state at
// step `step`.
void World::forces_in_region(std::int64_t step) {
  const double dt = cfg_.dt, length = cfg_.length, r = radius_;
  const double touch2 = 4.0 * r * r;
  const double i_pair = 0.5 * inertia_;
  const DrumState drum = drum_state(cfg_, static_cast<double>(step - settle_steps_) * cfg_.dt);
  const ContactLaw& tl = tablet_law_;
  const ContactLaw& wl = wall_law_;
  const double eta_t = tl.eta_coeff(), eta_w = wl.eta_coeff();
  const auto& off = nbl_.offsets();
  const auto& nbr = nbl_.partners();
  auto& hist = nbl_.history();
  auto& p = p_;
  // The team may be smaller than requested (OMP_THREAD_LIMIT): gather only the live buffers.
  const int n = n_, nthreads = omp_get_num_threads();
  const int t = omp_get_thread_num();
  if (t == 0) live_threads_ = nthreads;
  double vmax = thread_vmax_[t];
  long contacts = 0;
  {
    double* buf = thread_buf_[t].data();
    std::fill(buf, buf + 6 * static_cast<size_t>(n), 0.0);
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const Vec3 xi{p.x[i], p.y[i], p.z[i]}, vi{p.vx[i], p.vy[i], p.vz[i]};
      const Vec3 wi{p.wx[i], p.wy[i], p.wz[i]};
      double* bi = buf + 6 * i;
      for (int k = off[i]; k < off[i + 1]; ++k) {
        const int j = nbr[k];
        const double dx = xi.x - p.x[j], dy = xi.y - p.y[j];
        const double dz = periodic_delta(xi.z - p.z[j], length);
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 >= touch2) {
          Vec3& sp = hist[k].spring;
          if (sp.x != 0 || sp.y != 0 || sp.z != 0) sp = {};
          continue;
        }
        const double d = std::sqrt(d2), inv = 1.0 / d;
        const Vec3 nrm{dx * inv, dy * inv, dz * inv};
        const double overlap = 2.0 * r - d, lever = r - 0.5 * overlap;
        const Vec3 wsum{wi.x + p.wx[j], wi.y + p.wy[j], wi.z + p.wz[j]};
        const Vec3 v_rel = vi - Vec3{p.vx[j], p.vy[j], p.vz[j]} - lever * cross(wsum, nrm);
        const Vec3 w_rel{wi.x - p.wx[j], wi.y - p.wy[j], wi.z - p.wz[j]};
        vmax = faster_max(vmax, -dot(v_rel, nrm));
        const ContactOut c =
            apply_law(tl, eta_t, nrm, overlap, v_rel, w_rel, lever, dt, i_pair, hist[k].spring);
        ++contacts;
        double* bj = buf + 6 * j;
        bi[0] += c.force.x; bi[1] += c.force.y; bi[2] += c.force.z;
        bj[0] -= c.force.x; bj[1] -= c.force.y; bj[2] -= c.force.z;
        bi[3] += c.torque.x + c.roll.x; bi[4] += c.torque.y + c.roll.y;
        bi[5] += c.torque.z + c.roll.z;
        bj[3] += c.torque.x - c.roll.x; bj[4] += c.torque.y - c.roll.y;
        bj[5] += c.torque.z - c.roll.z;
      }
    }
    // Implicit barrier above: all thread buffers complete. Gather in thread order, add the
    // wall and gravity (per particle: no sharing). No barrier after it: the next loop over
    // particles (the closing half kick) has the same static partition, so each thread only
    // reads forces it wrote itself.
#pragma omp for schedule(static) nowait
    for (int i = 0; i < n; ++i) {
      double f[6] = {0, 0, 0, 0, 0, 0};
      for (int q = 0; q < nthreads; ++q) {
        const double* b = thread_buf_[q].data() + 6 * i;
        for (int c = 0; c < 6; ++c) f[c] += b[c];
      }
      f[1] -= mass_ * cfg_.g;
      const Vec3 xi{p.x[i], p.y[i], p.z[i]}, vi{p.vx[i], p.vy[i], p.vz[i]};
      const Vec3 wi{p.wx[i], p.wy[i], p.wz[i]};
      WallHit hits[Wall::kMaxHits];
      const int nh = wall_->contacts(xi, r, drum, hits);
      auto& slots = wall_slots_[i];
      std::array<WallSlot, Wall::kMaxHits> next{};
      for (int h = 0; h < nh; ++h) {
        Vec3 spring{};
        for (const auto& s : slots)
          if (s.id == hits[h].id) spring = s.spring;
        const Vec3& nrm = hits[h].normal;
        const double lever = r - hits[h].overlap;
        const Vec3 point = xi - lever * nrm;
        const Vec3 v_rel = vi - lever * cross(wi, nrm) - wall_->velocity(point, drum);
        const Vec3 w_rel{wi.x, wi.y, wi.z - drum.theta_dot};
        vmax = faster_max(vmax, -dot(v_rel, nrm));
        const ContactOut c =
            apply_law(wl, eta_w, nrm, hits[h].overlap, v_rel, w_rel, lever, dt, inertia_, spring);
        ++contacts;
        f[0] += c.force.x; f[1] += c.force.y; f[2] += c.force.z;
        f[3] += c.torque.x + c.roll.x; f[4] += c.torque.y + c.roll.y;
        f[5] += c.torque.z + c.roll.z;
        next[h] = {hits[h].id, spring};
      }
      slots = next;
      p.fx[i] = f[0]; p.fy[i] = f[1]; p.fz[i] = f[2];
      p.tx[i] = f[3]; p.ty[i] = f[4]; p.tz[i] = f[5];
    }
  }
  // Per-thread results, combined on demand (max and sum do not depend on the order).
  thread_vmax_[t] = vmax;
  thread_contacts_[t] = contacts;
}

double World::max_impact_speed() const {
  double v = 0;
  for (double x : thread_vmax_) v = std::fmax(v, x);
  return v;
}

long World::pair_contacts() const {
  long c = 0;
  for (int q = 0; q < live_threads_; ++q) c += thread_contacts_[q];
  return c;
}

Energy World::energy() const {
  Energy e;
  const DrumState drum = this->drum();
  for (int i = 0; i < n_; ++i) {
    e.kinetic += 0.5 * mass_ * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
    e.rotational +=
        0.5 * inertia_ * (p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i]);
    e.potential += mass_ * cfg_.g * p_.y[i];
    WallHit hits[Wall::kMaxHits];
    const int nh = wall_->contacts({p_.x[i], p_.y[i], p_.z[i]}, radius_, drum, hits);
    for (int h = 0; h < nh; ++h) e.elastic += 0.4 * wall_law_.kn * std::pow(hits[h].overlap, 2.5);
  }
  const auto& off = nbl_.offsets();
  const auto& nbr = nbl_.partners();
  for (int i = 0; i < n_; ++i)
    for (int k = off[i]; k < off[i + 1]; ++k) {
      const int j = nbr[k];
      const double dz = periodic_delta(p_.z[i] - p_.z[j], cfg_.length);
      const double d = std::sqrt((p_.x[i] - p_.x[j]) * (p_.x[i] - p_.x[j]) +
                                 (p_.y[i] - p_.y[j]) * (p_.y[i] - p_.y[j]) + dz * dz);
      if (d < 2.0 * radius_) e.elastic += 0.4 * tablet_law_.kn * std::pow(2.0 * radius_ - d, 2.5);
    }
  return e;
}

void World::save(std::string& out) const {
  bin::put(out, n_);
  bin::put(out, step_);
  bin::put(out, max_impact_speed());
  for (const auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz,
                        &p_.fx, &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.x0, &p_.y0, &p_.z0})
    bin::put_vec(out, *v);
  bin::put_vec(out, wall_slots_);
  bin::put_vec(out, nbl_.offsets());
  bin::put_vec(out, nbl_.partners());
  bin::put_vec(out, nbl_.history());
  bin::put(out, nbl_.builds());
}

void World::load(const std::string& in, size_t& pos) {
  n_ = bin::get<int>(in, pos);
  step_ = bin::get<std::int64_t>(in, pos);
  thread_vmax_.assign(threads_, 0.0);
  thread_vmax_[0] = bin::get<double>(in, pos);
  for (auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx,
                  &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.x0, &p_.y0, &p_.z0}) {
    *v = bin::get_vec<double>(in, pos);
    if (static_cast<int>(v->size()) != n_) throw std::runtime_error("checkpoint is inconsistent");
  }
  wall_slots_ = bin::get_vec<std::array<WallSlot, Wall::kMaxHits>>(in, pos);
  auto off = bin::get_vec<std::int32_t>(in, pos);
  auto nbr = bin::get_vec<std::int32_t>(in, pos);
  auto hist = bin::get_vec<PairHistory>(in, pos);
  const long builds = bin::get<long>(in, pos);
  nbl_.restore(std::move(off), std::move(nbr), std::move(hist), builds);
  for (auto& b : thread_buf_) b.assign(6 * static_cast<size_t>(n_), 0.0);
}

}  // namespace vibrocoat::dem
