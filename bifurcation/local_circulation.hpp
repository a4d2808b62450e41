/// Definition B of the circulation speed (MODEL.md): the drift of the frozen-position map at
/// psi* averaged over its attractor, omega_B = sum Delta psi / (sum cycles T), with the
/// attractor's period and the period-doubling verdict of the single tablet. Any rule the map
/// supports (mu = inf with stick or limit, finite mu; e = 0).
#pragma once
#include <string>

#include "hybrid/models/drum_tablet.hpp"

namespace vibrocoat::bifurcation {

struct LocalCirculation {
  double omega_circ = 0;        // rad/s (NaN if the map failed)
  int period = 0;               // map returns per attractor period (0: none found up to 16)
  double cycles_per_orbit = 0;  // forcing periods per attractor period (the motion's period)
  /// The motion repeats only after more than 1.5 forcing periods: two impact phases (as at
  /// Fr 5) or one impact every two cycles (as at Fr 6).
  bool period_doubled = false;
  bool ok = false;
  std::string method;           // the map's description, or why it failed
};

/// Iterates the frozen-position map `iterations` times from relative rest at phase 0 (the
/// first half is the transient) and averages the drift over the rest.
LocalCirculation local_circulation(const hybrid::models::DrumTabletParams& params,
                                   double psi_star, long iterations);

}  // namespace vibrocoat::bifurcation
