#include "hybrid/models/drum_kinematics.hpp"

#include <numbers>

namespace vibrocoat::hybrid::models {

DrumKinematics::DrumKinematics(double R, double a_over_R, double Fr, double g)
    : R_(R), eps_(a_over_R), Fr_(Fr), g_(g),
      omega_(std::sqrt(Fr * g / (a_over_R * R))), period_(2 * std::numbers::pi / omega_) {}

double DrumKinematics::theta_change(double t0, double tau) const {
  return 2 * eps_ * std::cos(omega_ * (t0 + 0.5 * tau)) * std::sin(0.5 * omega_ * tau);
}

Vec2 DrumKinematics::centre_change(double t0, double tau) const {
  const double a = theta(t0), d = theta_change(t0, tau);
  const double mid = a + 0.5 * d, s = std::sin(0.5 * d);
  return {-2 * R_ * std::sin(mid) * s, 2 * R_ * std::cos(mid) * s};
}

double DrumKinematics::normal_rest(double t, double psi) const {
  const double w = theta_dot(t);
  return R_ * theta_ddot(t) * std::cos(psi) + R_ * w * w * (1 + std::sin(psi)) +
         g_ * std::cos(psi + theta(t));
}

double DrumKinematics::tangential_rest(double t, double psi) const {
  const double w = theta_dot(t);
  return R_ * theta_ddot(t) * (1 + std::sin(psi)) - R_ * w * w * std::cos(psi) +
         g_ * std::sin(psi + theta(t));
}

double DrumKinematics::normal_rest_rate(double t, double psi) const {
  const double w = theta_dot(t), wd = theta_ddot(t);
  return R_ * theta_dddot(t) * std::cos(psi) + 2 * R_ * w * wd * (1 + std::sin(psi)) -
         g_ * w * std::sin(psi + theta(t));
}

double DrumKinematics::tangential_rest_rate(double t, double psi) const {
  const double w = theta_dot(t), wd = theta_ddot(t);
  return R_ * theta_dddot(t) * (1 + std::sin(psi)) - 2 * R_ * w * wd * std::cos(psi) +
         g_ * w * std::cos(psi + theta(t));
}

}  // namespace vibrocoat::hybrid::models
