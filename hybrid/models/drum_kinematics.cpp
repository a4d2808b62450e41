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

double DrumKinematics::normal_rest(const DrumMotion& m, double psi) const {
  return R_ * m.accel * std::cos(psi) + R_ * m.rate * m.rate * (1 + std::sin(psi)) +
         g_ * std::cos(psi + m.theta);
}

double DrumKinematics::tangential_rest(const DrumMotion& m, double psi) const {
  return R_ * m.accel * (1 + std::sin(psi)) - R_ * m.rate * m.rate * std::cos(psi) +
         g_ * std::sin(psi + m.theta);
}

double DrumKinematics::normal_rest_rate(const DrumMotion& m, double psi) const {
  return R_ * m.jerk * std::cos(psi) + 2 * R_ * m.rate * m.accel * (1 + std::sin(psi)) -
         g_ * m.rate * std::sin(psi + m.theta);
}

double DrumKinematics::tangential_rest_rate(const DrumMotion& m, double psi) const {
  return R_ * m.jerk * (1 + std::sin(psi)) - 2 * R_ * m.rate * m.accel * std::cos(psi) +
         g_ * m.rate * std::cos(psi + m.theta);
}

double DrumKinematics::normal_rest_slope(const DrumMotion& m, double psi) const {
  return -R_ * m.accel * std::sin(psi) + R_ * m.rate * m.rate * std::cos(psi) -
         g_ * std::sin(psi + m.theta);
}

double DrumKinematics::tangential_rest_slope(const DrumMotion& m, double psi) const {
  return R_ * m.accel * std::cos(psi) + R_ * m.rate * m.rate * std::sin(psi) +
         g_ * std::cos(psi + m.theta);
}

}  // namespace vibrocoat::hybrid::models
