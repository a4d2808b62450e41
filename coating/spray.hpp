/// The coating spray, fixed in the drum frame (MODEL.md: pivot at the origin, drum centre at
/// (R, 0), y up at rest, z axial and periodic over [0, length)).
///
/// A nozzle at `nozzle` sprays `rate` kg/s of coating solids into a cone of full angle
/// `cone_angle` about `direction`, uniformly in solid angle. Every `interval` s of coating time the
/// interval's mass rate * interval is split equally over `rays` rays sampled in the cone
/// ("discrete drop", Toschkoff et al.): a ray's mass goes to the tablet it reaches first; a ray
/// that reaches the drum wall first is missed. The periodic z axis makes the spray periodic too
/// (a row of nozzles every `length`), as the bed is.
///
/// The "zone" method is the simpler comparison: a tablet is exposed while its centre is inside
/// the cone and above the plane y = zone_bottom (drum frame); the interval's mass is split
/// equally over the exposed tablets (exposure = time inside); missed only when the zone is empty.
///
/// Defaults: for the article's 200 mm drum with 800 tablets the settled bed's top tablets have
/// their centres at y ~ -0.016 m in the drum frame (its free surface near -0.012 m; measured after
/// the 0.3 s settling, docs/coating.md); the nozzle sits at y = 0.06 m, ~72 mm above
/// it on the drum's vertical centre line, aimed straight down with a 40 degree full cone, so the
/// spray covers a spot of ~52 mm diameter (about a quarter of the bed's 190 mm width); the zone
/// method's zone is the cone above y = -0.03 m (the top ~1.5 tablet layers).
#pragma once
#include <cstdint>
#include <string>

#include "dem_lite/vec3.hpp"

namespace vibrocoat::coating {

using dem::Vec3;

enum class SprayMethod { Rays, Zone };

struct SprayConfig {
  SprayMethod method = SprayMethod::Rays;
  Vec3 nozzle{0.1, 0.06, -1};       // drum frame (m); z < 0: the middle of the axial length
  Vec3 direction{0, -1, 0};        // normalised on use
  double cone_angle = 40;          // full cone angle (degrees)
  double rate = 1e-5;              // coating solids (kg/s)
  int rays = 2000;                 // rays per interval
  double interval = 2e-3;          // s of coating time between evaluations
  double start = 0.5;              // vibration time at which the spray opens (s)
  double gap = 0.1;                // a pass ends after this long unexposed (s); > 1 period at Fr 2
  double zone_bottom = -0.03;      // zone method: lower face of the zone (drum frame y, m)
  std::uint64_t seed = 1;          // ray sampling seed
  double production_time = 3600;   // coating time of the extrapolation (s)
  double visit_share = 0.01;       // a pass of less than this share of the mean pass mass is a
                                   // glimpse, not a visit (the visits' statistics; coating/passes.hpp)

  /// Throws dem::ConfigError naming the key (spray_<field>), value and allowed range; the
  /// nozzle must lie inside the drum of radius R.
  void validate(double R) const;
  /// Every field that changes the coating result (for the checkpoint key).
  std::string key() const;
};

/// Unit vector of ray `k` of the interval with index `interval` (deterministic: a counter-based
/// generator of (seed, interval, k), so a resumed run draws the same rays): uniform in solid angle
/// inside the cone of half angle `half_angle` (rad) about the unit `axis`.
Vec3 cone_ray(const Vec3& axis, double half_angle, std::uint64_t seed, std::int64_t interval,
              int k);

/// Distance along o + t u (|u| = 1, o inside) to the drum's cylinder of radius R about (R, 0).
double distance_to_drum_wall(const Vec3& o, const Vec3& u, double R);

/// The splitmix64 finaliser: a stateless hash turning a counter into 64 random bits.
std::uint64_t splitmix64(std::uint64_t x);
/// Uniform in [0, 1) from 53 bits.
inline double unit_double(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

}  // namespace vibrocoat::coating
