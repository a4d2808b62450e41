/// The DEM's NaN watchdog: finds the first particle whose position, velocity, spin or force is
/// not finite (a blown-up contact anywhere in the bed, not only particle 0). One pass over the
/// particle arrays, so the caller runs it between chunks of steps. Inside a chunk the neighbour
/// list's build catches a position that is not finite or beyond kMaxReachRadii drum radii before
/// it becomes a cell index (World::advance then stops and throws BlowUp), so a blow-up between
/// the watchdog's passes is reported in the same terms.
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "dem_lite/world.hpp"

namespace vibrocoat::dem {

struct NonFinite {
  int particle = -1;      // index in ParticleArrays
  std::string quantity;   // "x", "vy", "wz", "fx", ...
  double value = 0;       // the offending value (NaN, +-inf, or a position beyond the reach)
};

/// The lowest-index particle with a non-finite state component, or nullopt if all are finite.
std::optional<NonFinite> first_non_finite(const ParticleArrays& p);

/// "particle 3 has x = inf at t = 0.001000 s (step 500)".
std::string describe(const NonFinite& bad, double t, std::int64_t step);

/// A blow-up found inside World::advance, at the step whose drift produced it (the world stops
/// there, its forces not evaluated); what() is "DEM state blew up: " and describe().
class BlowUp : public std::runtime_error {
 public:
  BlowUp(NonFinite where, double t, std::int64_t step);
  NonFinite where;
  double t = 0;
  std::int64_t step = 0;
};

}  // namespace vibrocoat::dem
