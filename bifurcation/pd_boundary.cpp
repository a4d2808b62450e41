#include "bifurcation/pd_boundary.hpp"

#include <omp.h>

namespace vibrocoat::bifurcation {

PeriodicOrbit settle_on_orbit(const PoincareMap& map, const Vec& x0, double lambda,
                              int transient, int period) {
  Vec x = x0;
  try {
    for (int k = 0; k < transient; ++k) x = map.step(x, lambda, MapRequest{}).x;
  } catch (const MapError&) {
    PeriodicOrbit none;
    none.lambda = lambda;
    return none;
  }
  PeriodicOrbit orbit = find_periodic_orbit(map, x, lambda, period);
  if (orbit.converged) evaluate_orbit(map, orbit);
  return orbit;
}

std::vector<BoundaryPoint> period_doubling_boundary(const MapFamily& family,
                                                    const std::vector<double>& second_values,
                                                    const Vec& x0, double lambda_start,
                                                    int transient,
                                                    const ContinuationOptions& options,
                                                    int threads) {
  const int count = static_cast<int>(second_values.size());
  std::vector<BoundaryPoint> out(second_values.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (int i = 0; i < count; ++i) {
    BoundaryPoint& b = out[i];
    b.second = second_values[i];
    try {
      const auto map = family(b.second);
      const PeriodicOrbit start = settle_on_orbit(*map, x0, lambda_start, transient);
      if (!start.converged) {
        b.note = "no period-1 orbit at the start value";
        continue;
      }
      const Branch br = continue_branch(*map, start, options);
      for (const auto& sp : br.special) {
        const bool smooth = sp.type == "period_doubling";
        const bool flip = sp.note.find("-1") != std::string::npos;
        if (!smooth && !flip) continue;
        b.found = true;
        b.type = sp.type;
        b.lambda = sp.lambda;
        b.lambda_lo = sp.lambda_lo;
        b.lambda_hi = sp.lambda_hi;
        b.converged = sp.converged;
        b.multiplier = sp.multiplier.real();
        break;
      }
      if (!b.found) b.note = "no period doubling on the branch (" + br.end_reason + ")";
    } catch (const std::exception& e) {
      b.note = e.what();
    }
  }
  return out;
}

}  // namespace vibrocoat::bifurcation
