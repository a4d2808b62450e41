#include "hybrid/hybrid_system.hpp"

namespace vibrocoat::hybrid {

void HybridSystem::guard_rates(int mode, double, const double*, const Vec&, double*) const {
  throw std::logic_error("guard_rates not provided for mode " + mode_name(mode));
}

void HybridSystem::exact_flow(int mode, double, const Vec&, const Vec&, double, Vec&) const {
  throw std::logic_error("no exact flow for mode " + mode_name(mode));
}

Transition HybridSystem::admit(int mode, double, const Vec& x, const Vec& p) const {
  return Transition{{}, mode, x, p, false};
}

}  // namespace vibrocoat::hybrid
