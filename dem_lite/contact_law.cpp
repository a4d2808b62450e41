#include "dem_lite/contact_law.hpp"

#include <cmath>
#include <numbers>

#include "dem_lite/config.hpp"

namespace vibrocoat::dem {

double effective_young(double young, double poisson) {
  return young / (2.0 * (1.0 - poisson * poisson));
}

double effective_shear(double young, double poisson) {
  const double shear = young / (2.0 * (1.0 + poisson));
  return shear / (2.0 * (2.0 - poisson));
}

double hertz_contact_time(double m_eff, double r_eff, double e_eff, double v) {
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * v), 0.2);
}

CollisionResult integrate_collision(const ContactLaw& law, double v, int steps) {
  const double e_eff = 0.75 * law.kn / std::sqrt(law.r_eff);
  const double h = hertz_contact_time(law.m_eff, law.r_eff, e_eff, v) / steps;
  // State (delta, delta'); accel = -F_n / m*.
  auto accel = [&](double d, double dd) {
    return d > 0 ? -law.normal_force(d, dd) / law.m_eff : 0.0;
  };
  double d = 0, dd = v, t = 0, dmax = 0;
  for (long k = 0; k < 100L * steps; ++k) {
    const double k1x = dd, k1v = accel(d, dd);
    const double k2x = dd + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1x, dd + 0.5 * h * k1v);
    const double k3x = dd + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2x, dd + 0.5 * h * k2v);
    const double k4x = dd + h * k3v, k4v = accel(d + h * k3x, dd + h * k3v);
    const double dn = d + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double ddn = dd + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (dn <= 0 && k > 0) {
      // Separation inside the step: interpolate the crossing linearly in delta.
      const double frac = d / (d - dn);
      t += frac * h;
      return {-(dd + frac * (ddn - dd)) / v, t, dmax};
    }
    d = dn;
    dd = ddn;
    t += h;
    dmax = std::fmax(dmax, d);
  }
  return {0.0, t, dmax};  // never separated (over-damped): e = 0
}

ContactLaw make_contact_law(double young, double poisson, double r_eff, double m_eff, double e,
                            double v_ref, double mu, double mu_roll) {
  ContactLaw law;
  const double e_star = effective_young(young, poisson);
  law.kn = 4.0 / 3.0 * e_star * std::sqrt(r_eff);
  law.kt_coeff = 8.0 * effective_shear(young, poisson) * std::sqrt(r_eff);
  law.mu = mu;
  law.mu_roll = mu_roll;
  law.r_eff = r_eff;
  law.m_eff = m_eff;
  law.e_target = e;
  law.v_ref = v_ref;
  const double ln_e = std::log(e);
  law.beta_t = -2.0 * std::sqrt(5.0 / 6.0) * ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
  if (e >= 1.0) return law;
  // e(c) falls monotonically from 1 at c = 0: bracket, then bisect.
  auto restitution = [&](double c) {
    ContactLaw trial = law;
    trial.cn = c;
    return integrate_collision(trial, v_ref, 2000).restitution;
  };
  // Natural scale of c: k_n * (contact time) makes the damping term comparable to the elastic one.
  double hi = law.kn * hertz_contact_time(m_eff, r_eff, e_star, v_ref) * 0.01;
  for (int i = 0; i < 200 && restitution(hi) > e; ++i) hi *= 2.0;
  double lo = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restitution(mid) > e ? lo : hi) = mid;
  }
  law.cn = 0.5 * (lo + hi);
  if (!(restitution(law.cn) > 0)) throw ConfigError("restitution target cannot be calibrated");
  return law;
}

}  // namespace vibrocoat::dem
