#include "dem_lite/watchdog.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <utility>

namespace vibrocoat::dem {

std::optional<NonFinite> first_non_finite(const ParticleArrays& p) {
  const std::array<std::pair<const char*, const std::vector<double>*>, 12> fields{{
      {"x", &p.x}, {"y", &p.y}, {"z", &p.z}, {"vx", &p.vx}, {"vy", &p.vy}, {"vz", &p.vz},
      {"wx", &p.wx}, {"wy", &p.wy}, {"wz", &p.wz}, {"fx", &p.fx}, {"fy", &p.fy}, {"fz", &p.fz}}};
  std::optional<NonFinite> first;
  for (const auto& [name, values] : fields) {
    const std::vector<double>& v = *values;
    // Only particles before the best hit so far can improve on it.
    const size_t end = first ? static_cast<size_t>(first->particle) : v.size();
    for (size_t i = 0; i < end && i < v.size(); ++i)
      if (!std::isfinite(v[i])) {
        first = NonFinite{static_cast<int>(i), name, v[i]};
        break;
      }
  }
  return first;
}

std::string describe(const NonFinite& bad, double t, std::int64_t step) {
  return fmt::format("particle {} has {} = {} at t = {:.6f} s (step {})", bad.particle,
                     bad.quantity, bad.value, t, step);
}

BlowUp::BlowUp(NonFinite w, double time, std::int64_t at)
    : std::runtime_error("DEM state blew up: " + describe(w, time, at)),
      where(std::move(w)),
      t(time),
      step(at) {}

}  // namespace vibrocoat::dem
