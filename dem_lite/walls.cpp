#include "dem_lite/walls.hpp"

#include <numbers>

namespace vibrocoat::dem {

DrumState drum_state(const DemConfig& cfg, double tau) {
  DrumState s;
  s.R = cfg.R;
  if (tau > 0) {
    const double w = cfg.omega();
    s.theta = cfg.a_over_R * std::sin(w * tau);
    s.theta_dot = cfg.a_over_R * w * std::cos(w * tau);
    s.cos_t = std::cos(s.theta);
    s.sin_t = std::sin(s.theta);
  }
  return s;
}

int CylinderWall::contacts(const Vec3& r, double radius, const DrumState& drum,
                           WallHit* hits) const {
  const Vec3 c = drum.centre();
  const double dx = r.x - c.x, dy = r.y - c.y, rho2 = dx * dx + dy * dy;
  // Most particles are far from the wall: a squared test with a margin far above rounding
  // skips the square root and leaves the result of the exact test below unchanged.
  const double inner = R_ - radius;
  if (inner > 0 && rho2 < (1.0 - 1e-9) * inner * inner) return 0;
  const double rho = std::sqrt(rho2);
  const double overlap = rho + radius - R_;
  if (overlap <= 0 || rho == 0) return 0;
  hits[0] = {0, overlap, {-dx / rho, -dy / rho, 0}};
  return 1;
}

double CylinderWall::distance(const Vec3& r, const DrumState& drum) const {
  const Vec3 c = drum.centre();
  return R_ - std::hypot(r.x - c.x, r.y - c.y);
}

PlateWall::PlateWall(double R, int plates) : R_(R), n_(plates), sin_(plates), cos_(plates) {
  for (int k = 0; k < n_; ++k) {
    const double psi = 2.0 * std::numbers::pi * k / n_;
    sin_[k] = std::sin(psi);
    cos_[k] = std::cos(psi);
  }
}

long PlateWall::nearest_plate(const Vec3& d) const {
  return static_cast<long>(std::floor(polar_angle(d, R_) * n_ / (2.0 * std::numbers::pi) + 0.5));
}

// The plane of plate k has the inward normal (-sin psi_k, cos psi_k) and passes through
// C + R (sin psi_k, -cos psi_k), C = (R, 0).
double PlateWall::height(const Vec3& d, long k, Vec3& normal) const {
  const long m = ((k % n_) + n_) % n_;
  const double s = sin_[m], c = cos_[m];
  normal = {-s, c, 0};
  return -(d.x - R_) * s + d.y * c + R_;
}

int PlateWall::contacts(const Vec3& r, double radius, const DrumState& drum,
                        WallHit* hits) const {
  // Every plate is at least R from the centre: a sphere inside the circle of radius R - radius
  // touches none (most of the bed), which saves the angle computation.
  const Vec3 c = drum.centre();
  const double dx = r.x - c.x, dy = r.y - c.y, reach = R_ - radius;
  if (reach > 0 && dx * dx + dy * dy <= reach * reach) return 0;
  const Vec3 d = drum.to_drum(r);
  const long k0 = nearest_plate(d);
  int count = 0;
  for (long k = k0 - 1; k <= k0 + 1; ++k) {
    Vec3 normal;
    const double overlap = radius - height(d, k, normal);
    if (overlap <= 0) continue;
    hits[count++] = {static_cast<int>(((k % n_) + n_) % n_), overlap, drum.from_drum(normal)};
  }
  return count;
}

double PlateWall::distance(const Vec3& r, const DrumState& drum) const {
  const Vec3 d = drum.to_drum(r);
  const long k0 = nearest_plate(d);
  double best = 1e300;
  Vec3 normal;
  for (long k = k0 - 1; k <= k0 + 1; ++k) best = std::fmin(best, height(d, k, normal));
  return best;
}

std::unique_ptr<Wall> make_wall(const DemConfig& cfg) {
  if (cfg.wall == WallKind::Plates) return std::make_unique<PlateWall>(cfg.R, cfg.plates);
  return std::make_unique<CylinderWall>(cfg.R);
}

}  // namespace vibrocoat::dem
