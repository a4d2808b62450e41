#include "dem_lite/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "dem_lite/biconvex_contact.hpp"
#include "dem_lite/biconvex_filter.hpp"
#include "dem_lite/binary_io.hpp"
#include "dem_lite/checkpoint_checks.hpp"
#include "dem_lite/rigid_body.hpp"
#include "dem_lite/topology.hpp"
#include "dem_lite/wall_impacts.hpp"
#include "dem_lite/watchdog.hpp"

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
    // The spring's force is capped at mu F_n (the slider: the spring then carries exactly the
    // Coulomb force); the damping acts only while the contact sticks, so that no viscous force
    // is stored as elastic displacement, which the spring would give back (LIGGGHTS'
    // tangential_history).
    ft = -kt * spring;
    const double ft2 = dot(ft, ft), cap = law.mu * fn;
    if (ft2 > cap * cap) {
      ft = (cap / std::sqrt(ft2)) * ft;
      spring = (-1.0 / kt) * ft;
    } else {
      ft -= eta * vt;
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

/// 1 / R* of two features' radii of curvature (inf: flat, negative: concave), guarded: a pair of
/// (nearly) flat or conforming surfaces is given the curvature of `fallback`.
inline double inverse_effective_radius(double ra, double rb, double fallback) {
  const double inv = 1.0 / ra + 1.0 / rb;
  return inv > 1.0 / (1e3 * fallback) ? inv : 1.0 / fallback;
}

/// Every per-particle array, in checkpoint order.
template <class P>
auto particle_fields(P& p) {
  return std::array{&p.x,  &p.y,  &p.z,  &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz,
                    &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz, &p.x0, &p.y0, &p.z0,
                    &p.qw, &p.qx, &p.qy, &p.qz, &p.lx, &p.ly, &p.lz};
}

}  // namespace

void ParticleArrays::resize(int n) {
  for (auto* v : particle_fields(*this)) v->assign(n, 0.0);
  qw.assign(n, 1.0);
}


World::World(const DemConfig& cfg) : cfg_(cfg), support_(cfg.tablet) {
  cfg_.validate();
  wall_ = make_wall(cfg_);
  biconvex_ = cfg_.shape == TabletShape::Biconvex;
  // Automatic: one thread per physical core, for both shapes (dem_lite/topology.hpp says why).
  threads_ = cfg_.threads > 0 ? cfg_.threads : default_threads();
  radius_ = cfg_.radius();
  mass_ = cfg_.mass();
  inertia_ = inertia_axial_ = 0.4 * mass_ * radius_ * radius_;
  if (biconvex_) {
    const BiconvexMass bm = biconvex_mass(cfg_.tablet, cfg_.density);
    mass_ = bm.mass;
    inertia_ = bm.i_transverse;
    inertia_axial_ = bm.i_axial;
    top_ = TopInertia(inertia_, inertia_axial_);
    // Reference laws: face on face (cap-cap, R* = R_c / 2) and face on a plate (R* = R_c).
    const double rc = cfg_.tablet.cap_radius();
    tablet_law_ = make_contact_law(cfg_.young, cfg_.poisson, 0.5 * rc, 0.5 * mass_,
                                   cfg_.e_tablet, cfg_.e_ref_speed, cfg_.mu_tablet,
                                   cfg_.rolling_resistance);
    wall_law_ = make_contact_law(cfg_.young, cfg_.poisson, rc, mass_, cfg_.e_wall,
                                 cfg_.e_ref_speed, cfg_.mu_wall, cfg_.rolling_resistance);
    // The radii the fine detection returns (biconvex_contact.hpp): R_c, r_b; the wall's inf or -R.
    wall_radius_ = cfg_.wall == WallKind::Plates ? std::numeric_limits<double>::infinity() : -cfg_.R;
    const double radii[2] = {support_.rc, support_.rb};
    for (int ia = 0; ia < 2; ++ia) {
      for (int ib = 0; ib < 2; ++ib)
        pair_laws_[ia][ib] =
            law_at(tablet_law_, 1.0 / inverse_effective_radius(radii[ia], radii[ib], rc));
      wall_laws_[ia] = law_at(wall_law_, 1.0 / inverse_effective_radius(radii[ia], wall_radius_, rc));
    }
  } else {
    tablet_law_ = make_contact_law(cfg_.young, cfg_.poisson, 0.5 * radius_, 0.5 * mass_,
                                   cfg_.e_tablet, cfg_.e_ref_speed, cfg_.mu_tablet,
                                   cfg_.rolling_resistance);
    wall_law_ = make_contact_law(cfg_.young, cfg_.poisson, wall_->contact_radius(radius_), mass_,
                                 cfg_.e_wall, cfg_.e_ref_speed, cfg_.mu_wall,
                                 cfg_.rolling_resistance);
  }
  touch_ = cfg_.contact_diameter();
  settle_steps_ = std::llround(cfg_.settle / cfg_.dt);
  const double a = cfg_.amplitude(), margin = 2.0 * touch_;
  // Beyond the reach a restored position is refused too (check_restored_particles).
  NeighborBox box{-a - margin, 2.0 * cfg_.R + a + margin, -cfg_.R - a - margin,
                  cfg_.R + a + margin, cfg_.length, kMaxReachRadii * cfg_.R};
  nbl_.configure(box, touch_ * (1.0 + cfg_.skin), threads_);
  per_thread_.assign(threads_, {});
}

ContactLaw World::feature_law(const ContactLaw& ref, double ra, double rb, bool wall) const {
  const auto index = [this](double r) { return r == support_.rc ? 0 : r == support_.rb ? 1 : -1; };
  const int ia = index(ra), ib = wall ? (rb == wall_radius_ ? 0 : -1) : index(rb);
  if (ia >= 0 && ib >= 0) return wall ? wall_laws_[ia] : pair_laws_[ia][ib];
  return law_at(ref, 1.0 / inverse_effective_radius(ra, rb, cfg_.tablet.cap_radius()));
}

ContactLaw World::law_at(const ContactLaw& ref, double r_star) const {
  ContactLaw law = ref;
  const double s = r_star / ref.r_eff, root = std::sqrt(s);
  law.kn *= root;
  law.kt_coeff *= root;
  law.cn *= std::pow(s, 0.3);  // c_n ~ k_n^(3/5) at fixed m* keeps the restitution
  law.r_eff = r_star;
  return law;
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
}

void World::set_orientation(int i, const Quat& q) {
  const Quat u = normalized(q);
  p_.qw[i] = u.w;
  p_.qx[i] = u.x;
  p_.qy[i] = u.y;
  p_.qz[i] = u.z;
  update_spin(i);
}

void World::set_angular_velocity(int i, const Vec3& w) {
  p_.wx[i] = w.x;
  p_.wy[i] = w.y;
  p_.wz[i] = w.z;
  if (!biconvex_) return;
  // L = q I q* omega.
  const Quat q = orientation(i);
  const Vec3 wb = rotate_inverse(q, w);
  const Vec3 L = rotate(q, {inertia_ * wb.x, inertia_ * wb.y, inertia_axial_ * wb.z});
  p_.lx[i] = L.x;
  p_.ly[i] = L.y;
  p_.lz[i] = L.z;
}

// omega from (q, L) for biconvex tablets (spheres carry omega directly).
inline void World::update_spin(int i) {
  if (!biconvex_) return;
  const Vec3 w = top_angular_velocity(orientation(i), {p_.lx[i], p_.ly[i], p_.lz[i]}, top_);
  p_.wx[i] = w.x;
  p_.wy[i] = w.y;
  p_.wz[i] = w.z;
}

void World::insert() {
  // Spheres: a square lattice of spacing 1.08 d in the cross-section. Biconvex tablets: lying
  // nearly flat (axis within 0.1 rad of vertical), so the lattice is 1.1 (thickness + 0.1 band
  // diameter) high and 1.08 bounding diameters wide.
  const double d = touch_, r = 0.5 * touch_;
  const double s = 1.08 * d;
  const double sy = biconvex_ ? 1.1 * (cfg_.tablet.total_thickness() +
                                       0.1 * cfg_.tablet.band_diameter)
                              : s;
  const int nz = std::max(1, static_cast<int>(cfg_.length / (1.02 * d)));
  const double sz = cfg_.length / nz;
  const double reach = cfg_.R - r - 0.1 * d;  // keep clear of the wall (and the plates' flats)
  std::vector<std::tuple<double, double, double>> sites;  // (y, x, z)
  const int m = static_cast<int>(cfg_.R / std::min(s, sy)) + 2;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = -m; iy <= m; ++iy)
      for (int ix = -m; ix <= m; ++ix) {
        const double px = cfg_.R + (ix + 0.5 * (iz % 2)) * s, py = (iy + 0.5 * (iz % 2)) * sy;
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
  if (biconvex_) {
    // Body z -> world y, then a tilt below 0.1 rad about a random horizontal axis.
    const Quat flat = axis_angle({1, 0, 0}, -0.5 * std::numbers::pi);
    for (int i = 0; i < n_; ++i) {
      const double phi = rng.uniform(0, 2 * std::numbers::pi), tilt = rng.uniform(0, 0.1);
      set_orientation(i, axis_angle({std::cos(phi), 0, std::sin(phi)}, tilt) * flat);
    }
  }
  prepare();
}

Unbinnable World::build_neighbors() {
  const Unbinnable bad = nbl_.build(p_.x.data(), p_.y.data(), p_.z.data(), n_);
  if (bad.particle >= 0) return bad;
  index_pairs();
  balance_threads();
  return bad;
}

void World::blow_up(const Unbinnable& bad) const {
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  throw BlowUp({bad.particle, kAxes[bad.axis], bad.value}, time(), step_);
}

namespace {
/// Bounds of `parts` contiguous ranges of equal total weight (bounds[0] = 0, bounds[parts] = n).
void split_by_weight(const std::vector<double>& w, int parts, std::vector<int>& bounds) {
  const int n = static_cast<int>(w.size());
  double total = 0;
  for (double x : w) total += x;
  bounds.assign(parts + 1, n);
  bounds[0] = 0;
  double acc = 0;
  int t = 1;
  for (int i = 0; i < n && t < parts; ++i) {
    acc += w[i];
    while (t < parts && acc >= total * t / parts) bounds[t++] = i + 1;
  }
}
}  // namespace

// The expected cost of each particle's work in a step, in units of a listed pair's distance test:
// its pairs (a bounding-sphere overlap's cap stage and axes ~4 (biconvex) or contact law ~8
// (spheres), a touching biconvex pair's fine check ~300), its integration and gather ~16, a wall
// contact ~16 (spheres) or ~40 (biconvex, the exact cylinder or plane). One split serves every
// loop of the step, so a thread gathers the pair slots it wrote itself (slots written by the
// other thread cross between the cores, which costs more than any imbalance it would fix). The
// partition changes only which thread does the work, never its result.
void World::balance_threads() {
  const auto& off = nbl_.offsets();
  const auto& nbr = nbl_.partners();
  const auto& hist = nbl_.history();
  const double near_cost = biconvex_ ? 4.0 : 8.0, touch_cost = biconvex_ ? 300.0 : 0.0;
  const double wall_cost = biconvex_ ? 40.0 : 16.0, touch2 = touch_ * touch_;
  std::vector<double> work(n_);
  for (int i = 0; i < n_; ++i) {
    double w = 16.0;
    for (int k = off[i]; k < off[i + 1]; ++k) {
      const int j = nbr[k];
      const double dx = p_.x[i] - p_.x[j], dy = p_.y[i] - p_.y[j];
      const double dz = periodic_delta(p_.z[i] - p_.z[j], cfg_.length);
      const Vec3& sp = hist[k].spring;  // non-zero: in contact at the last force evaluation
      w += 1.0 + (dx * dx + dy * dy + dz * dz < touch2 ? near_cost : 0.0) +
           (sp.x != 0 || sp.y != 0 || sp.z != 0 ? touch_cost : 0.0);
    }
    for (const auto& slot : wall_slots_[i]) w += slot.id >= 0 ? wall_cost : 0.0;
    work[i] = w;
  }
  split_by_weight(work, threads_, split_);
}

void World::index_pairs() {
  const auto& off = nbl_.offsets();
  const auto& nbr = nbl_.partners();
  const size_t pairs = nbr.size();
  pair_out_.resize(9 * pairs);
  pair_touch_.assign(pairs, 0);
  pair_reuse_.assign(biconvex_ ? pairs : 0, {});  // certificates follow no pair across builds
  rev_off_.assign(n_ + 1, 0);
  for (size_t k = 0; k < pairs; ++k) ++rev_off_[nbr[k] + 1];
  for (int i = 0; i < n_; ++i) rev_off_[i + 1] += rev_off_[i];
  rev_pair_.resize(pairs);
  std::vector<std::int32_t> fill(rev_off_.begin(), rev_off_.end() - 1);
  for (int i = 0; i < n_; ++i)
    for (int k = off[i]; k < off[i + 1]; ++k) rev_pair_[fill[nbr[k]]++] = k;
}

void World::refresh_axes() {
  axis_.resize(n_);
  for (int i = 0; i < n_; ++i) axis_[i] = body_z(orientation(i));
}

void World::prepare() {
  for (int i = 0; i < n_; ++i) {
    p_.x0[i] = p_.x[i];
    p_.y0[i] = p_.y[i];
    p_.z0[i] = p_.z[i];
    update_spin(i);
  }
  refresh_axes();
  if (const Unbinnable bad = build_neighbors(); bad.particle >= 0) blow_up(bad);
#pragma omp parallel num_threads(threads_)
  forces_in_region(step_);
}

void World::step() { advance(1); }

// The steps run inside one parallel region with two barriers per step: after the drift (the
// pair loop reads every position) and after the pair loop (the gather reads every pair's
// slot). The gather, the closing half kick and the next step's half kick + drift are loops over
// the same split (split_, changed only inside the rebuild's `single`, between
// barriers), so a thread only touches the particles it wrote itself in between.
// The rebuild decision is the OR of per-thread flags read after the drift barrier; a thread
// writes its flag again only in the next drift, after the pair-loop barrier, when every thread
// has read it.
void World::advance(std::int64_t steps) {
  if (steps <= 0) return;
  const double dt = cfg_.dt, h = 0.5 * dt;
  const double im = 1.0 / mass_, ii = cfg_.rotation ? 1.0 / inertia_ : 0.0;
  const double length = cfg_.length;
  const double limit = 0.5 * cfg_.skin * touch_, limit2 = limit * limit;
  const bool top = biconvex_ && cfg_.rotation;
  const TopInertia in = top_;
  refresh_axes();  // the orientations may have been set or restored since the last call
  auto& p = p_;
  auto& axis = axis_;
  const int n = n_;
  const std::int64_t first = step_;
  Unbinnable bad;             // a position the list refused (written in the rebuild's `single`)
  std::int64_t stopped = -1;  // ... at this step of the chunk
  // `spin`: derive omega from the new L. Inside a run only the closing half kick of the last
  // step needs it (the drift derives omega at the new orientation for the forces; the opening
  // kick's would be overwritten unread), so omega is up to date whenever advance() returns.
  auto half_kick = [&p, &axis, h, im, ii, top, in](int i, bool spin) {
    p.vx[i] += h * im * p.fx[i];
    p.vy[i] += h * im * p.fy[i];
    p.vz[i] += h * im * p.fz[i];
    if (top) {
      p.lx[i] += h * p.tx[i];
      p.ly[i] += h * p.ty[i];
      p.lz[i] += h * p.tz[i];
      if (!spin) return;
      const Vec3 w = top_angular_velocity(axis[i], {p.lx[i], p.ly[i], p.lz[i]}, in);
      p.wx[i] = w.x;
      p.wy[i] = w.y;
      p.wz[i] = w.z;
    } else {
      p.wx[i] += h * ii * p.tx[i];
      p.wy[i] += h * ii * p.ty[i];
      p.wz[i] += h * ii * p.tz[i];
    }
  };
  // The exact free rotation over dt at constant L, the new axis, then omega from it.
  auto rotate_drift = [&p, &axis, dt, in](int i) {
    const Vec3 L{p.lx[i], p.ly[i], p.lz[i]};
    const Quat q = top_free_rotation({p.qw[i], p.qx[i], p.qy[i], p.qz[i]}, axis[i], L, dt, in);
    p.qw[i] = q.w;
    p.qx[i] = q.x;
    p.qy[i] = q.y;
    p.qz[i] = q.z;
    axis[i] = body_z(q);
    const Vec3 w = top_angular_velocity(axis[i], L, in);
    p.wx[i] = w.x;
    p.wy[i] = w.y;
    p.wz[i] = w.z;
  };
#pragma omp parallel num_threads(threads_)
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    const std::vector<int>& split = split_;  // rebuilt in place, never reallocated
    for (std::int64_t s = 1; s <= steps; ++s) {
      bool moved = false;
      for (int part = t; part < threads_; part += team)
      for (int i = split[part]; i < split[part + 1]; ++i) {
        half_kick(i, false);
        p.x[i] += dt * p.vx[i];
        p.y[i] += dt * p.vy[i];
        double z = p.z[i] + dt * p.vz[i];
        if (z >= length) z -= length;
        else if (z < 0) z += length;
        p.z[i] = z;
        if (top) rotate_drift(i);
        // Neighbour update test: moved more than skin / 2 since the last build (the bounding
        // sphere is centred on the centroid, so rotation never invalidates the list), or not
        // finite (NaN fails every comparison): the rebuild then refuses the position.
        const double dx = p.x[i] - p.x0[i], dy = p.y[i] - p.y0[i];
        const double dz = periodic_delta(z - p.z0[i], length);
        moved = moved || !(dx * dx + dy * dy + dz * dz <= limit2);
      }
      per_thread_[t].moved = moved ? 1 : 0;
      barrier_.wait(team);
      bool rebuild = false;
      for (int q = 0; q < team; ++q) rebuild = rebuild || per_thread_[q].moved;
      if (rebuild) {
#pragma omp single
        {
          for (int i = 0; i < n; ++i) {
            p.x0[i] = p.x[i];
            p.y0[i] = p.y[i];
            p.z0[i] = p.z[i];
          }
          bad = build_neighbors();
          if (bad.particle >= 0) stopped = s;
        }  // the barrier closing `single` publishes `stopped` to every thread
        if (stopped >= 0) break;
      }
      forces_in_region(first + s);
      for (int part = t; part < threads_; part += team)
        for (int i = split[part]; i < split[part + 1]; ++i) half_kick(i, s == steps);
    }
  }
  if (stopped >= 0) {
    step_ = first + stopped;
    blow_up(bad);
  }
  step_ = first + steps;
}

// Called by every thread of a parallel region (orphaned work-sharing loops), for the state at
// step `step`.
void World::forces_in_region(std::int64_t step) {
  const double dt = cfg_.dt, length = cfg_.length, r = radius_;
  const double touch2 = touch_ * touch_;
  const double i_pair = 0.5 * inertia_;
  const DrumState drum = drum_state(cfg_, static_cast<double>(step - settle_steps_) * cfg_.dt);
  const ContactLaw& tl = tablet_law_;
  const ContactLaw& wl = wall_law_;
  const double eta_t = tl.eta_coeff(), eta_w = wl.eta_coeff();
  const TabletConstants& tc = support_;
  const bool biconvex = biconvex_, cap_stage = cfg_.cap_filter, reuse = cfg_.contact_reuse;
  const auto& off = nbl_.offsets();
  const auto& nbr = nbl_.partners();
  auto& hist = nbl_.history();
  auto& p = p_;
  const auto& axis = axis_;
  double* out = pair_out_.data();
  std::uint8_t* touch = pair_touch_.data();
  const int t = omp_get_thread_num(), team = omp_get_num_threads();
  if (t == 0 && live_threads_ != team) live_threads_ = team;  // no store in the steady state
  double vmax = per_thread_[t].vmax;
  long contacts = 0;
  std::array<long long, 7> stages{};  // listed, bounding, cap, separated, fine, contacts, reused
  for (int part = t; part < threads_; part += team)
  for (int i = split_[part]; i < split_[part + 1]; ++i) {
    const Vec3 xi{p.x[i], p.y[i], p.z[i]}, vi{p.vx[i], p.vy[i], p.vz[i]};
    const Vec3 wi{p.wx[i], p.wy[i], p.wz[i]};
    const Quat qi{p.qw[i], p.qx[i], p.qy[i], p.qz[i]};
    const Vec3 ai = biconvex ? axis[i] : Vec3{};
    for (int k = off[i]; k < off[i + 1]; ++k) {
      const int j = nbr[k];
      double* o = out + 9 * static_cast<size_t>(k);
      const double dx = xi.x - p.x[j], dy = xi.y - p.y[j];
      const double dz = periodic_delta(xi.z - p.z[j], length);
      const double d2 = dx * dx + dy * dy + dz * dz;
      ++stages[0];
      Vec3& sp = hist[k].spring;
      auto no_contact = [&] {
        if (sp.x != 0 || sp.y != 0 || sp.z != 0) sp = {};
        touch[k] = 0;
      };
      if (d2 >= touch2) {
        no_contact();
        continue;
      }
      ++stages[1];
      if (!biconvex) {
        const Vec3 wj{p.wx[j], p.wy[j], p.wz[j]};
        const double d = std::sqrt(d2), inv = 1.0 / d;
        const Vec3 nrm{dx * inv, dy * inv, dz * inv};
        const double overlap = 2.0 * r - d, lever = r - 0.5 * overlap;
        const Vec3 v_rel = vi - Vec3{p.vx[j], p.vy[j], p.vz[j]} - lever * cross(wi + wj, nrm);
        vmax = faster_max(vmax, -dot(v_rel, nrm));
        const ContactOut c = apply_law(tl, eta_t, nrm, overlap, v_rel, wi - wj, lever, dt,
                                       i_pair, sp);
        ++contacts;
        const Vec3 ti = c.torque + c.roll, tj = c.torque - c.roll;
        touch[k] = 1;
        o[0] = c.force.x; o[1] = c.force.y; o[2] = c.force.z;
        o[3] = ti.x; o[4] = ti.y; o[5] = ti.z;
        o[6] = tj.x; o[7] = tj.y; o[8] = tj.z;
        continue;
      }
      // The stages read only centroids and axes; the rest of j's state once a fine check runs.
      const Vec3 xj = xi - Vec3{dx, dy, dz};
      const Vec3& aj = axis[j];
      if (cap_stage && biconvex_pair_filter(tc, xi, ai, xj, aj, true) != FilterStage::Fine) {
        no_contact();
        continue;
      }
      ++stages[2];
      // Separating axes first: the last step's normal (a separated pair stays separated along
      // it while it moves little), then the centre line (a new pair's usual gap).
      Vec3& last = hist[k].axis;
      if ((dot(last, last) > 0 && biconvex_separated_along(tc, xi, ai, xj, aj, last)) ||
          biconvex_separated_along(tc, xi, ai, xj, aj, (-1.0 / std::sqrt(d2)) * Vec3{dx, dy, dz})) {
        ++stages[3];
        no_contact();
        continue;
      }
      ++stages[4];
      const Pose a{xi, qi}, b{xj, {p.qw[j], p.qx[j], p.qy[j], p.qz[j]}};
      bool reused = false;
      const ContactGeometry cg =
          reuse ? biconvex_pair_reusing(tc, a, b, pair_reuse_[k], reused) : biconvex_pair(tc, a, b);
      stages[6] += reused;
      last = cg.normal;
      if (!(cg.overlap > 0)) {
        no_contact();
        continue;
      }
      ++stages[5];
      const Vec3 nrm = -cg.normal;  // toward i
      const Vec3 ri = cg.point - a.x, rj = cg.point - b.x;
      const Vec3 wj{p.wx[j], p.wy[j], p.wz[j]};
      const Vec3 v_rel = vi + cross(wi, ri) - Vec3{p.vx[j], p.vy[j], p.vz[j]} - cross(wj, rj);
      vmax = faster_max(vmax, -dot(v_rel, nrm));
      const ContactLaw law = feature_law(tl, cg.radius_a, cg.radius_b, false);
      const ContactOut c = apply_law(law, law.eta_coeff(), nrm, cg.overlap, v_rel, wi - wj, 0.0,
                                     dt, i_pair, sp);
      ++contacts;
      const Vec3 ti = cross(ri, c.force) + c.roll, tj = -cross(rj, c.force) - c.roll;
      touch[k] = 1;
      o[0] = c.force.x; o[1] = c.force.y; o[2] = c.force.z;
      o[3] = ti.x; o[4] = ti.y; o[5] = ti.z;
      o[6] = tj.x; o[7] = tj.y; o[8] = tj.z;
    }
  }
  // After this barrier every pair slot is written. Each particle sums its slots in the list's
  // order and adds the wall and gravity (per particle: no sharing). No barrier after it: the
  // next loop over particles (the closing half kick) has the same partition, so each thread
  // only reads forces it wrote itself.
  barrier_.wait(team);
  for (int part = t; part < threads_; part += team)
  for (int i = split_[part]; i < split_[part + 1]; ++i) {
    double f[6] = {0, 0, 0, 0, 0, 0};
    for (int k = off[i]; k < off[i + 1]; ++k) {
      if (!touch[k]) continue;
      const double* o = out + 9 * static_cast<size_t>(k);
      for (int c = 0; c < 6; ++c) f[c] += o[c];
    }
    for (int m = rev_off_[i]; m < rev_off_[i + 1]; ++m) {
      if (!touch[rev_pair_[m]]) continue;
      const double* o = out + 9 * static_cast<size_t>(rev_pair_[m]);
      f[0] -= o[0]; f[1] -= o[1]; f[2] -= o[2];
      f[3] += o[6]; f[4] += o[7]; f[5] += o[8];
    }
    f[1] -= mass_ * cfg_.g;
    const Vec3 xi{p.x[i], p.y[i], p.z[i]}, vi{p.vx[i], p.vy[i], p.vz[i]};
    const Vec3 wi{p.wx[i], p.wy[i], p.wz[i]};
    WallHit hits[Wall::kMaxHits];
    // Biconvex: the bounding sphere's wall hits are the candidates (plates: their planes).
    const int nh = wall_->contacts(xi, biconvex ? 0.5 * touch_ : r, drum, hits);
    auto& slots = wall_slots_[i];
    std::array<WallSlot, Wall::kMaxHits> next{};
    int kept = 0;
    for (int h = 0; h < nh; ++h) {
      Vec3 spring{};
      for (const auto& s : slots)
        if (s.id == hits[h].id) spring = s.spring;
      ContactOut c;
      if (!biconvex) {
        const Vec3& nrm = hits[h].normal;
        const double lever = r - hits[h].overlap;
        const Vec3 point = xi - lever * nrm;
        const Vec3 v_rel = vi - lever * cross(wi, nrm) - wall_->velocity(point, drum);
        const Vec3 w_rel{wi.x, wi.y, wi.z - drum.theta_dot};
        vmax = faster_max(vmax, -dot(v_rel, nrm));
        c = apply_law(wl, eta_w, nrm, hits[h].overlap, v_rel, w_rel, lever, dt, inertia_, spring);
        if (impacts_) impacts_->contact(i, nrm, point, c.force);
        c.torque += c.roll;
      } else {
        const Pose a{xi, {p.qw[i], p.qx[i], p.qy[i], p.qz[i]}};
        ContactGeometry cg;
        if (cfg_.wall == WallKind::Plates) {
          const Vec3& up = hits[h].normal;  // the plate's plane, inward normal
          const Vec3 origin = xi - (0.5 * touch_ - hits[h].overlap) * up;
          if (cap_stage && biconvex_plane_filter(tc, a, origin, up, true) != FilterStage::Fine)
            continue;
          cg = biconvex_plane(tc, a, origin, up);
        } else {
          const Vec3 centre = drum.centre(), axis{0, 0, 1};
          if (cap_stage && biconvex_cylinder_filter(tc, a, centre, axis, cfg_.R, true) !=
                               FilterStage::Fine)
            continue;
          cg = biconvex_cylinder(tc, a, centre, axis, cfg_.R);
        }
        if (!(cg.overlap > 0)) continue;
        const Vec3 nrm = -cg.normal;  // from the wall toward the tablet
        const Vec3 ri = cg.point - xi;
        const Vec3 v_rel = vi + cross(wi, ri) - wall_->velocity(cg.point, drum);
        const Vec3 w_rel{wi.x, wi.y, wi.z - drum.theta_dot};
        vmax = faster_max(vmax, -dot(v_rel, nrm));
        const ContactLaw law = feature_law(wl, cg.radius_a, cg.radius_b, true);
        c = apply_law(law, law.eta_coeff(), nrm, cg.overlap, v_rel, w_rel, 0.0, dt, inertia_,
                      spring);
        if (impacts_) impacts_->contact(i, nrm, cg.point, c.force);
        c.torque = cross(ri, c.force) + c.roll;
      }
      ++contacts;
      f[0] += c.force.x; f[1] += c.force.y; f[2] += c.force.z;
      f[3] += c.torque.x; f[4] += c.torque.y; f[5] += c.torque.z;
      next[kept++] = {hits[h].id, spring};
    }
    if (impacts_) impacts_->particle(i, step, drum, xi, vi, wi);
    slots = next;
    p.fx[i] = f[0]; p.fy[i] = f[1]; p.fz[i] = f[2];
    p.tx[i] = f[3]; p.ty[i] = f[4]; p.tz[i] = f[5];
  }
  // Per-thread results, combined on demand (max and sums do not depend on the order).
  ThreadSlot& mine = per_thread_[t];
  mine.vmax = vmax;
  mine.contacts = contacts;
  auto& acc = mine.stages;  // cumulative per thread: only their sum means something
  for (int c = 0; c < 7; ++c) acc[c] += stages[c];
}

double World::max_impact_speed() const {
  double v = 0;
  for (const auto& slot : per_thread_) v = std::fmax(v, slot.vmax);
  return v;
}

long World::pair_contacts() const {
  long c = 0;
  for (int q = 0; q < live_threads_; ++q) c += per_thread_[q].contacts;
  return c;
}

StageCounts World::stage_counts() const {
  StageCounts s;
  for (const auto& slot : per_thread_) {
    const auto& a = slot.stages;
    s.listed += a[0];
    s.bounding += a[1];
    s.cap += a[2];
    s.separated += a[3];
    s.fine += a[4];
    s.contacts += a[5];
    s.reused += a[6];
  }
  return s;
}

void World::reset_stage_counts() {
  for (auto& slot : per_thread_) slot.stages = {};
}

Energy World::energy() const {
  Energy e;
  const DrumState drum = this->drum();
  const BiconvexGeometry& geo = cfg_.tablet;
  const double rf = geo.cap_radius();
  for (int i = 0; i < n_; ++i) {
    const Vec3 xi{p_.x[i], p_.y[i], p_.z[i]};
    e.kinetic += 0.5 * mass_ * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
    e.potential += mass_ * cfg_.g * p_.y[i];
    WallHit hits[Wall::kMaxHits];
    if (!biconvex_) {
      e.rotational +=
          0.5 * inertia_ * (p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i]);
      const int nh = wall_->contacts(xi, radius_, drum, hits);
      for (int h = 0; h < nh; ++h)
        e.elastic += 0.4 * wall_law_.kn * std::pow(hits[h].overlap, 2.5);
      continue;
    }
    const Pose a{xi, orientation(i)};
    e.rotational += top_kinetic_energy(a.q, {p_.lx[i], p_.ly[i], p_.lz[i]}, top_);
    const int nh = wall_->contacts(xi, 0.5 * touch_, drum, hits);
    for (int h = 0; h < nh; ++h) {
      const ContactGeometry cg =
          cfg_.wall == WallKind::Plates
              ? biconvex_plane(geo, a, xi - (0.5 * touch_ - hits[h].overlap) * hits[h].normal,
                               hits[h].normal)
              : biconvex_cylinder(geo, a, drum.centre(), {0, 0, 1}, cfg_.R);
      if (cg.overlap > 0)
        e.elastic += 0.4 *
                     law_at(wall_law_, 1.0 / inverse_effective_radius(cg.radius_a, cg.radius_b, rf))
                         .kn *
                     std::pow(cg.overlap, 2.5);
    }
  }
  const auto& off = nbl_.offsets();
  const auto& nbr = nbl_.partners();
  for (int i = 0; i < n_; ++i)
    for (int k = off[i]; k < off[i + 1]; ++k) {
      const int j = nbr[k];
      const double dx = p_.x[i] - p_.x[j], dy = p_.y[i] - p_.y[j];
      const double dz = periodic_delta(p_.z[i] - p_.z[j], cfg_.length);
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (d >= touch_) continue;
      if (!biconvex_) {
        e.elastic += 0.4 * tablet_law_.kn * std::pow(2.0 * radius_ - d, 2.5);
        continue;
      }
      const Pose a{{p_.x[i], p_.y[i], p_.z[i]}, orientation(i)};
      const Pose b{a.x - Vec3{dx, dy, dz}, orientation(j)};
      const ContactGeometry cg = biconvex_pair(geo, a, b);
      if (cg.overlap > 0)
        e.elastic +=
            0.4 *
            law_at(tablet_law_, 1.0 / inverse_effective_radius(cg.radius_a, cg.radius_b, rf)).kn *
            std::pow(cg.overlap, 2.5);
    }
  return e;
}

void World::save(std::string& out) const {
  bin::put(out, n_);
  bin::put(out, step_);
  bin::put(out, max_impact_speed());
  for (const auto* v : particle_fields(p_)) bin::put_vec(out, *v);
  bin::put_vec(out, wall_slots_);
  bin::put_vec(out, nbl_.offsets());
  bin::put_vec(out, nbl_.partners());
  bin::put_vec(out, nbl_.history());
  bin::put(out, nbl_.builds());
  const StageCounts s = stage_counts();
  for (long long c : {s.listed, s.bounding, s.cap, s.separated, s.fine, s.contacts})
    bin::put(out, c);
}

WorldState World::read_state(const std::string& in, size_t& pos) const {
  WorldState s;
  s.n = bin::get<int>(in, pos);
  if (s.n != cfg_.particles)
    bin::inconsistent("it holds " + std::to_string(s.n) + " particles, the scene has " +
                      std::to_string(cfg_.particles));
  s.step = bin::get<std::int64_t>(in, pos);
  s.max_impact_speed = bin::get<double>(in, pos);
  const auto count = static_cast<size_t>(s.n);
  for (auto* v : particle_fields(s.p))
    *v = bin::get_vec_n<double>(in, pos, count, "a particle field");
  check_restored_particles(cfg_, s.n, s.step, s.p);
  s.wall_slots = bin::get_vec_n<std::array<WallSlot, Wall::kMaxHits>>(in, pos, count,
                                                                      "the wall-contact sets");
  s.offsets = bin::get_vec_n<std::int32_t>(in, pos, count + 1, "the neighbour-list offsets");
  s.partners = bin::get_vec<std::int32_t>(in, pos);
  s.history = bin::get_vec_n<PairHistory>(in, pos, s.partners.size(), "the pair histories");
  check_restored_contacts(s.n, s.offsets, s.partners, s.history, s.wall_slots,
                          cfg_.wall == WallKind::Plates ? cfg_.plates : 1);
  s.builds = bin::get<long>(in, pos);
  for (auto& c : s.stages) c = bin::get<long long>(in, pos);
  if (!(s.max_impact_speed >= 0 && s.max_impact_speed < 1e300) || s.builds < 0 ||
      std::any_of(s.stages.begin(), s.stages.end(), [](long long c) { return c < 0; }))
    throw std::runtime_error("checkpoint is inconsistent: negative or non-finite counters");
  return s;
}

void World::adopt(WorldState&& s) {
  n_ = s.n;
  step_ = s.step;
  p_ = std::move(s.p);
  wall_slots_ = std::move(s.wall_slots);
  nbl_.restore(std::move(s.offsets), std::move(s.partners), std::move(s.history), s.builds);
  per_thread_.assign(threads_, {});
  per_thread_[0].vmax = s.max_impact_speed;
  for (int c = 0; c < 6; ++c) per_thread_[0].stages[c] = s.stages[c];  // reuses are not (world.hpp)
  index_pairs();  // the reverse index, pair slots and thread split follow from the restored state
  balance_threads();
}

}  // namespace vibrocoat::dem
