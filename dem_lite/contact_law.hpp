/// One contact law for tablet-tablet and tablet-wall contacts (the article's Table II): Hertz
/// normal force with Kuwabara-Kono viscoelastic damping,
///   F_n = max(0, k_n delta^(3/2) + c delta^(1/2) d(delta)/dt),  k_n = (4/3) E* sqrt(R*),
/// and a Mindlin spring-slider in the tangent plane, k_t = 8 G* sqrt(R* delta), its force capped
/// at mu F_n (Coulomb), so that resting contacts hold; the tangential damping acts only while the
/// contact sticks (a sliding contact carries exactly mu F_n, none of it stored as spring). The damping constant c is calibrated by
/// bisection on a numerically integrated two-body collision so that the restitution equals the
/// target at a reference impact speed (Kuwabara-Kono restitution falls with speed, 1 - e ~ v^(1/5)).
/// Sources: Kuwabara & Kono (1987), Brilliantov et al. (1996) PRE 53 5382, Mindlin (1949),
/// Thornton (2013) for the capped spring; tangential damping as LIGGGHTS' Hertz model.
#pragma once

namespace vibrocoat::dem {

struct ContactLaw {
  double kn = 0;        // Hertz stiffness (N / m^(3/2))
  double cn = 0;        // Kuwabara-Kono damping constant (N s / m^(3/2))
  double kt_coeff = 0;  // k_t = kt_coeff sqrt(delta)  (8 G* sqrt(R*))
  double beta_t = 0;    // tangential damping ratio factor: eta_t = beta_t sqrt(k_t m*)
  double mu = 0;        // Coulomb friction
  double mu_roll = 0;   // rolling resistance coefficient
  double r_eff = 0;     // R* (m)
  double m_eff = 0;     // m* (kg)
  double e_target = 1;  // restitution the damping was calibrated for
  double v_ref = 0;     // at this impact speed (m/s)

  /// Normal force magnitude (>= 0) at overlap delta > 0 and overlap rate ddelta.
  double normal_force(double delta, double ddelta) const {
    return normal_force_sqrt(delta, __builtin_sqrt(delta), ddelta);
  }
  /// The same with sqrt(delta) already at hand.
  double normal_force_sqrt(double delta, double sqrt_delta, double ddelta) const {
    const double f = sqrt_delta * (kn * delta + cn * ddelta);
    return f > 0 ? f : 0;
  }
  /// Tangential damping coefficient eta_t = beta_t sqrt(k_t m*) = eta_coeff delta^(1/4).
  double eta_coeff() const { return beta_t * __builtin_sqrt(kt_coeff * m_eff); }
};

/// Effective modulus E* of two bodies of the same material: E / (2 (1 - nu^2)).
double effective_young(double young, double poisson);
/// Effective shear modulus G* of two bodies of the same material: G / (2 (2 - nu)).
double effective_shear(double young, double poisson);

/// Builds the law for a contact of reduced radius r_eff and reduced mass m_eff, calibrating
/// the damping to restitution `e` at impact speed `v_ref`.
ContactLaw make_contact_law(double young, double poisson, double r_eff, double m_eff, double e,
                            double v_ref, double mu, double mu_roll);

/// Result of integrating one head-on two-body collision of the law (no gravity, no friction).
struct CollisionResult {
  double restitution = 0;    // outgoing over incoming normal speed
  double duration = 0;       // time with delta > 0 (s)
  double max_overlap = 0;    // m
};
/// Integrates m* delta'' = -F_n(delta, delta') from delta = 0, delta' = v to separation, with a
/// step of (elastic Hertz duration) / steps (RK4).
CollisionResult integrate_collision(const ContactLaw& law, double v, int steps = 4000);

/// Elastic Hertz contact duration 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Johnson, Contact Mechanics).
double hertz_contact_time(double m_eff, double r_eff, double e_eff, double v);

}  // namespace vibrocoat::dem
