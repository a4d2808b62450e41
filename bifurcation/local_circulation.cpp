#include "bifurcation/local_circulation.hpp"

#include <cmath>
#include <vector>

#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/orbit_diagram.hpp"

namespace vibrocoat::bifurcation {

LocalCirculation local_circulation(const hybrid::models::DrumTabletParams& params,
                                   double psi_star, long iterations) {
  LocalCirculation b;
  b.omega_circ = std::nan("");
  DrumMapOptions options;
  options.psi_star = psi_star;
  const DrumFrozenMap map(params, DrumParameter::Fr, options);
  try {
    Vec x = Vec::Zero(map.dimension());
    const long transient = iterations / 2;
    std::vector<Vec> states;
    double drift = 0, cycles = 0;
    for (long i = 0; i < iterations; ++i) {
      const auto step = map.step(x, params.Fr, {});
      x = step.x;
      if (i >= transient) {
        states.push_back(x);
        drift += step.drift;
        cycles += step.cycles;
      }
    }
    b.period = detect_period(map, states, 1e-7, 16);
    if (b.period > 0) b.cycles_per_orbit = cycles * b.period / static_cast<double>(states.size());
    b.period_doubled = b.cycles_per_orbit > 1.5;
    const double T = hybrid::models::DrumKinematics(params.R, params.a_over_R, params.Fr, params.g).period();
    b.omega_circ = cycles > 0 ? drift / (cycles * T) : 0.0;
    b.ok = true;
    b.method = map.description();
  } catch (const MapError& e) {
    b.method = std::string("frozen map failed: ") + e.what();
  }
  return b;
}

}  // namespace vibrocoat::bifurcation
