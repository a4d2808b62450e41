#include "hybrid/models/drum_kinematics.hpp"

#include <numbers>

namespace vibrocoat::hybrid::models {

DrumKinematics::DrumKinematics(double R, double a_over_R, double Fr, double g)
    : R_(R), eps_(a_over_R), Fr_(Fr), g_(g),
      omega_(std::sqrt(Fr * g / (a_over_R * R))), period_(2 * std::numbers::pi / omega_) {}

double DrumKinematics::theta_change(double t0, double tau) const {
  return 2 * eps_ * std::cos(omega_ * (t0 + 0.5 * tau)) * std::sin(0.5 * omega_ * tau);
}

DrumKinematics::CentreChange DrumKinematics::centre_change(double t0, double theta0,
                                                          double tau) const {
  const double d = theta_change(t0, tau);
  const double mid = theta0 + 0.5 * d, s = std::sin(0.5 * d);
  return {{-2 * R_ * std::sin(mid) * s, 2 * R_ * std::cos(mid) * s}, d};
}

WallAngles DrumKinematics::angles(const DrumMotion& m, double psi) const {
  return {std::cos(psi), std::sin(psi), std::cos(psi + m.theta), std::sin(psi + m.theta)};
}

double DrumKinematics::normal_rest(const DrumMotion& m, const WallAngles& a) const {
  return R_ * m.accel * a.cos_psi + R_ * m.rate * m.rate * (1 + a.sin_psi) + g_ * a.cos_abs;
}

double DrumKinematics::tangential_rest(const DrumMotion& m, const WallAngles& a) const {
  return R_ * m.accel * (1 + a.sin_psi) - R_ * m.rate * m.rate * a.cos_psi + g_ * a.sin_abs;
}

double DrumKinematics::normal_rest_rate(const DrumMotion& m, const WallAngles& a) const {
  return R_ * m.jerk * a.cos_psi + 2 * R_ * m.rate * m.accel * (1 + a.sin_psi) -
         g_ * m.rate * a.sin_abs;
}

double DrumKinematics::tangential_rest_rate(const DrumMotion& m, const WallAngles& a) const {
  return R_ * m.jerk * (1 + a.sin_psi) - 2 * R_ * m.rate * m.accel * a.cos_psi +
         g_ * m.rate * a.cos_abs;
}

double DrumKinematics::normal_rest_slope(const DrumMotion& m, const WallAngles& a) const {
  return -R_ * m.accel * a.sin_psi + R_ * m.rate * m.rate * a.cos_psi - g_ * a.sin_abs;
}

double DrumKinematics::tangential_rest_slope(const DrumMotion& m, const WallAngles& a) const {
  return R_ * m.accel * a.cos_psi + R_ * m.rate * m.rate * a.sin_psi + g_ * a.cos_abs;
}

}  // namespace vibrocoat::hybrid::models
