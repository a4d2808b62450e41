#include "coating/spray.hpp"

#include "dem_lite/config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace vibrocoat::coating {
namespace {

[[noreturn]] void bad(const std::string& key, double value, const std::string& range) {
  std::ostringstream s;
  s.precision(17);
  s << "key 'spray_" << key << "' = " << value << " is out of range: allowed " << range;
  throw dem::ConfigError("spray_" + key, s.str());
}

}  // namespace

void SprayConfig::validate(double R) const {
  if (!(cone_angle > 0 && cone_angle < 180)) bad("cone_angle", cone_angle, "(0, 180) degrees");
  if (!(rate > 0 && std::isfinite(rate))) bad("rate", rate, "(0, inf) kg/s");
  if (rays < 1) bad("rays", rays, "[1, inf)");
  if (!(interval > 0 && std::isfinite(interval))) bad("interval", interval, "(0, inf) s");
  if (!(start >= 0 && std::isfinite(start))) bad("start", start, "[0, inf) s");
  if (!(gap >= 0 && std::isfinite(gap))) bad("gap", gap, "[0, inf) s");
  if (!(production_time > 0)) bad("production_time", production_time, "(0, inf) s");
  if (!(visit_share >= 0 && visit_share < 1)) bad("visit_share", visit_share, "[0, 1)");
  if (norm(direction) == 0) bad("dir_y", direction.y, "a non-zero direction (dir_x, dir_y, dir_z)");
  const double rho = std::hypot(nozzle.x - R, nozzle.y);
  if (!(rho < R)) bad("y", nozzle.y, "a nozzle inside the drum: hypot(x - R, y) < R");
}

std::string SprayConfig::key() const {
  std::ostringstream s;
  s.precision(17);
  s << "spray method=" << (method == SprayMethod::Rays ? "rays" : "zone") << " nozzle="
    << nozzle.x << "," << nozzle.y << "," << nozzle.z << " dir=" << direction.x << ","
    << direction.y << "," << direction.z << " cone=" << cone_angle << " rate=" << rate
    << " rays=" << rays << " interval=" << interval << " start=" << start << " gap=" << gap
    << " zone_bottom=" << zone_bottom << " seed=" << seed;
  return s.str();
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Vec3 cone_ray(const Vec3& axis, double half_angle, std::uint64_t seed, std::int64_t interval,
              int k) {
  const std::uint64_t base =
      splitmix64(splitmix64(seed) ^ (static_cast<std::uint64_t>(interval) * 0x100000001b3ULL));
  const std::uint64_t key = base + 2 * static_cast<std::uint64_t>(k);
  const double u1 = unit_double(splitmix64(key)), u2 = unit_double(splitmix64(key + 1));
  // Uniform in solid angle: cos(theta) uniform on [cos(half_angle), 1].
  const double ct = 1.0 - u1 * (1.0 - std::cos(half_angle));
  const double st = std::sqrt(std::max(0.0, 1.0 - ct * ct)), ph = 2.0 * std::numbers::pi * u2;
  // An orthonormal frame (e1, e2, axis).
  const Vec3 helper = std::abs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 e1 = cross(axis, helper);
  e1 = (1.0 / norm(e1)) * e1;
  const Vec3 e2 = cross(axis, e1);
  return (st * std::cos(ph)) * e1 + (st * std::sin(ph)) * e2 + ct * axis;
}

double distance_to_drum_wall(const Vec3& o, const Vec3& u, double R) {
  // |(o + t u - C)_xy| = R, the positive root (o is inside).
  const double px = o.x - R, py = o.y;
  const double a = u.x * u.x + u.y * u.y;
  if (a < 1e-300) return std::numeric_limits<double>::infinity();
  const double b = px * u.x + py * u.y, c = px * px + py * py - R * R;
  return (-b + std::sqrt(std::max(0.0, b * b - a * c))) / a;
}

}  // namespace vibrocoat::coating
