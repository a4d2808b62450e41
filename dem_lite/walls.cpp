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
  const double dx = r.x - c.x, dy = r.y - c.y;
  const double rho = std::sqrt(dx * dx + dy * dy);
  const double overlap = rho + radius - R_;
  if (overlap <= 0 || rho == 0) return 0;
  hits[0] = {0, overlap, {-dx / rho, -dy / rho, 0}};
  return 1;
}

double CylinderWall::distance(const Vec3& r, const DrumState& drum) const {
  const Vec3 c = drum.centre();
  return R_ - std::hypot(r.x - c.x, r.y - c.y);
}

namespace {

/// Height of a drum-frame point above plate k's plane, and the plate's inward normal: the plane
/// has normal (-sin psi_k, cos psi_k) and passes C + R (sin psi_k, -cos psi_k), C = (R, 0).
double plate_height(const Vec3& d, double R, double psi, Vec3& normal) {
  const double s = std::sin(psi), c = std::cos(psi);
  normal = {-s, c, 0};
  return -(d.x - R) * s + d.y * c + R;
}

}  // namespace

int PlateWall::contacts(const Vec3& r, double radius, const DrumState& drum,
                        WallHit* hits) const {
  const Vec3 d = drum.to_drum(r);
  const double step = 2.0 * std::numbers::pi / n_;
  const long k0 = std::lround(polar_angle(d, R_) / step);
  int count = 0;
  for (long k = k0 - 1; k <= k0 + 1; ++k) {
    Vec3 normal;
    const double overlap = radius - plate_height(d, R_, k * step, normal);
    if (overlap <= 0) continue;
    const int id = static_cast<int>(((k % n_) + n_) % n_);
    hits[count++] = {id, overlap, drum.from_drum(normal)};
  }
  return count;
}

double PlateWall::distance(const Vec3& r, const DrumState& drum) const {
  const Vec3 d = drum.to_drum(r);
  const double step = 2.0 * std::numbers::pi / n_;
  const long k0 = std::lround(polar_angle(d, R_) / step);
  double best = 1e300;
  Vec3 normal;
  for (long k = k0 - 1; k <= k0 + 1; ++k)
    best = std::fmin(best, plate_height(d, R_, k * step, normal));
  return best;
}

std::unique_ptr<Wall> make_wall(const DemConfig& cfg) {
  if (cfg.wall == WallKind::Plates) return std::make_unique<PlateWall>(cfg.R, cfg.plates);
  return std::make_unique<CylinderWall>(cfg.R);
}

}  // namespace vibrocoat::dem
