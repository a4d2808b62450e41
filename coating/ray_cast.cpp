#include "coating/ray_cast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vibrocoat::coating {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Entry/exit of o + t u (|u| = 1) through the ball |x - c| <= r; false if it misses.
bool ball_interval(const Vec3& o, const Vec3& u, const Vec3& c, double r, double& t_in,
                   double& t_out) {
  const Vec3 d = o - c;
  const double b = dot(d, u), cc = dot(d, d) - r * r, disc = b * b - cc;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  t_in = -b - s;
  t_out = -b + s;
  return true;
}

}  // namespace

RayHit ray_sphere(const Vec3& o, const Vec3& u, const Vec3& c, double r) {
  RayHit h;
  double a, b;
  if (!ball_interval(o, u, c, r, a, b) || b < 0) return h;
  h.hit = true;
  h.t_in = a;
  h.t_out = b;
  return h;
}

RayHit ray_biconvex(const Vec3& o, const Vec3& u, const Vec3& c, const Quat& q,
                    const dem::BiconvexGeometry& g) {
  RayHit h;
  const Vec3 ob = dem::rotate_inverse(q, o - c), ub = dem::rotate_inverse(q, u);
  // Cylinder rho <= r_b (infinite along body z).
  double cyl_in = -kInf, cyl_out = kInf;
  const double rb = g.band_radius();
  const double a = ub.x * ub.x + ub.y * ub.y, b = ob.x * ub.x + ob.y * ub.y,
               cc = ob.x * ob.x + ob.y * ob.y - rb * rb;
  if (a > 1e-24) {
    const double disc = b * b - a * cc;
    if (disc < 0) return h;
    const double s = std::sqrt(disc);
    cyl_in = (-b - s) / a;
    cyl_out = (-b + s) / a;
  } else if (cc > 0) {
    return h;  // parallel to the axis, outside the band's radius
  }
  const double rc = g.cap_radius(), d = g.cap_centre_offset();
  double up_in, up_out, lo_in, lo_out;
  if (!ball_interval(ob, ub, {0, 0, -d}, rc, up_in, up_out)) return h;
  if (!ball_interval(ob, ub, {0, 0, d}, rc, lo_in, lo_out)) return h;
  const double t_in = std::max({cyl_in, up_in, lo_in});
  const double t_out = std::min({cyl_out, up_out, lo_out});
  if (t_in > t_out || t_out < 0) return h;
  h.hit = true;
  h.t_in = t_in;
  h.t_out = t_out;
  h.surface = cyl_in >= std::max(up_in, lo_in) ? Surface::Band : Surface::Cap;
  return h;
}

RayGrid::RayGrid(const BedView& view, double x_lo, double x_hi, double y_lo, double y_hi)
    : v_(view), x_lo_(x_lo), y_lo_(y_lo), periodic_(view.length > 0) {
  const double rb = view.bounding_radius(), w = 2.0 * rb;
  nx_ = std::max(1, static_cast<int>((x_hi - x_lo) / w));
  ny_ = std::max(1, static_cast<int>((y_hi - y_lo) / w));
  nz_ = periodic_ ? static_cast<int>(view.length / w) : 1;
  if (periodic_ && nz_ < 3)  // the nearest image per cell is unambiguous from 3 cells on
    throw std::invalid_argument("RayGrid: the periodic length holds fewer than 3 tablet diameters");
  cx_ = (x_hi - x_lo) / nx_;
  cy_ = (y_hi - y_lo) / ny_;
  cz_ = periodic_ ? view.length / nz_ : kInf;
  // Counting sort of (cell, tablet) for every cell a tablet's bounding box overlaps.
  std::vector<std::int32_t> cells;
  std::vector<std::int32_t> owner;
  cells.reserve(8 * static_cast<size_t>(view.n));
  owner.reserve(8 * static_cast<size_t>(view.n));
  auto clampi = [](long i, int n) { return static_cast<int>(std::clamp<long>(i, 0, n - 1)); };
  for (int i = 0; i < view.n; ++i) {
    const int ax = clampi(std::lround(std::floor((view.x[i] - rb - x_lo) / cx_)), nx_),
              bx = clampi(std::lround(std::floor((view.x[i] + rb - x_lo) / cx_)), nx_),
              ay = clampi(std::lround(std::floor((view.y[i] - rb - y_lo) / cy_)), ny_),
              by = clampi(std::lround(std::floor((view.y[i] + rb - y_lo) / cy_)), ny_);
    long az = 0, bz = 0;
    if (periodic_) {
      az = std::lround(std::floor((view.z[i] - rb) / cz_));
      bz = std::lround(std::floor((view.z[i] + rb) / cz_));
    }
    for (long kz = az; kz <= bz; ++kz)
      for (int ky = ay; ky <= by; ++ky)
        for (int kx = ax; kx <= bx; ++kx) {
          const int wz = static_cast<int>(((kz % nz_) + nz_) % nz_);
          cells.push_back(cell(kx, ky, wz));
          owner.push_back(i);
        }
  }
  start_.assign(static_cast<size_t>(nx_) * ny_ * nz_ + 1, 0);
  for (auto c : cells) ++start_[c + 1];
  for (size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
  items_.resize(cells.size());
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t k = 0; k < cells.size(); ++k) items_[fill[cells[k]]++] = owner[k];
}

RayHit RayGrid::test(int i, const Vec3& o, const Vec3& u) const {
  const Vec3 c{v_.x[i], v_.y[i], v_.z[i]};
  if (v_.shape == Shape::Sphere) return ray_sphere(o, u, c, v_.radius);
  return ray_biconvex(o, u, c, Quat{v_.qw[i], v_.qx[i], v_.qy[i], v_.qz[i]}, v_.biconvex);
}

FirstHit RayGrid::first_hit_brute_force(const Vec3& o, const Vec3& u, double t_max) const {
  FirstHit best;
  best.t = kInf;
  const int images = v_.length > 0 ? 1 : 0;
  for (int i = 0; i < v_.n; ++i)
    for (int k = -images; k <= images; ++k) {
      const Vec3 ok{o.x, o.y, o.z - k * v_.length};  // the ray against image k of tablet i
      const RayHit h = test(i, ok, u);
      const double t = std::max(h.t_in, 0.0);
      if (h.hit && t <= t_max && t < best.t) best = {i, t, h.surface};
    }
  if (best.index < 0) best.t = 0;
  return best;
}

FirstHit RayGrid::first_hit(const Vec3& o, const Vec3& u, double t_max) const {
  FirstHit best;
  best.t = kInf;
  // Clip to the box's x and y slabs.
  double t0 = 0, t1 = t_max;
  const double lo[2] = {x_lo_, y_lo_}, hi[2] = {x_lo_ + nx_ * cx_, y_lo_ + ny_ * cy_};
  const double oo[2] = {o.x, o.y}, uu[2] = {u.x, u.y};
  for (int a = 0; a < 2; ++a) {
    if (uu[a] == 0) {
      if (oo[a] < lo[a] || oo[a] > hi[a]) return {};
      continue;
    }
    double ta = (lo[a] - oo[a]) / uu[a], tb = (hi[a] - oo[a]) / uu[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return {};
  const Vec3 p = o + t0 * u;
  int ix = std::clamp(static_cast<int>(std::floor((p.x - x_lo_) / cx_)), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor((p.y - y_lo_) / cy_)), 0, ny_ - 1);
  long iz = periodic_ ? std::lround(std::floor(p.z / cz_)) : 0;
  const int sx = u.x > 0 ? 1 : -1, sy = u.y > 0 ? 1 : -1, sz = u.z > 0 ? 1 : -1;
  auto next_t = [&](double origin, double dir, double lo_edge, double width, long idx, int s) {
    if (dir == 0 || !std::isfinite(width)) return kInf;
    return (lo_edge + (idx + (s > 0 ? 1 : 0)) * width - origin) / dir;
  };
  double tmx = next_t(o.x, u.x, x_lo_, cx_, ix, sx), tmy = next_t(o.y, u.y, y_lo_, cy_, iy, sy),
         tmz = periodic_ ? next_t(o.z, u.z, 0.0, cz_, iz, sz) : kInf;
  const double dx = u.x != 0 ? cx_ / std::abs(u.x) : kInf,
               dy = u.y != 0 ? cy_ / std::abs(u.y) : kInf,
               dz = periodic_ && u.z != 0 ? cz_ / std::abs(u.z) : kInf;
  for (;;) {
    const int wz = periodic_ ? static_cast<int>(((iz % nz_) + nz_) % nz_) : 0;
    const int c = cell(ix, iy, wz);
    // The image of each binned tablet that overlaps this (unwrapped) cell.
    const double z_mid = periodic_ ? (static_cast<double>(iz) + 0.5) * cz_ : 0.0;
    for (std::int32_t k = start_[c]; k < start_[c + 1]; ++k) {
      const int i = items_[k];
      const double shift =
          periodic_ ? v_.length * std::round((z_mid - v_.z[i]) / v_.length) : 0.0;
      const RayHit h = test(i, {o.x, o.y, o.z - shift}, u);
      const double t = std::max(h.t_in, 0.0);
      if (h.hit && t <= t_max && t < best.t) best = {i, t, h.surface};
    }
    const double t_exit = std::min({tmx, tmy, tmz});
    if (best.index >= 0 && best.t <= t_exit) break;
    if (t_exit > t1) break;
    if (tmx <= tmy && tmx <= tmz) {
      ix += sx;
      if (ix < 0 || ix >= nx_) break;
      tmx += dx;
    } else if (tmy <= tmz) {
      iy += sy;
      if (iy < 0 || iy >= ny_) break;
      tmy += dy;
    } else {
      iz += sz;
      tmz += dz;
    }
  }
  if (best.index < 0) best.t = 0;
  return best;
}

}  // namespace vibrocoat::coating
