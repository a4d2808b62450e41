/// The DEM's NaN watchdog: finds the first particle whose position, velocity, spin or force is
/// not finite (a blown-up contact anywhere in the bed, not only particle 0). One pass over the
/// particle arrays, so the caller runs it between chunks of steps.
#pragma once
#include <optional>
#include <string>

#include "dem_lite/world.hpp"

namespace vibrocoat::dem {

struct NonFinite {
  int particle = -1;      // index in ParticleArrays
  std::string quantity;   // "x", "vy", "wz", "fx", ...
  double value = 0;       // the offending value (NaN or +-inf)
};

/// The lowest-index particle with a non-finite state component, or nullopt if all are finite.
std::optional<NonFinite> first_non_finite(const ParticleArrays& p);

}  // namespace vibrocoat::dem
