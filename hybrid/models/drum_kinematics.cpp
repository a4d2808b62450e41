#include "hybrid/models/drum_kinematics.hpp"

#include <limits>
#include <numbers>

namespace vibrocoat::hybrid::models {

DrumKinematics::DrumKinematics(double R, double a_over_R, double Fr, double g)
    : R_(R), eps_(a_over_R), Fr_(Fr), g_(g),
      omega_(std::sqrt(Fr * g / (a_over_R * R))), period_(2 * std::numbers::pi / omega_) {}

SinCos remembered_sincos(double x) {
  struct Slot {
    double x = std::numeric_limits<double>::quiet_NaN();
    SinCos v;
  };
  thread_local Slot slots[2];
  thread_local int older = 0;
  for (const Slot& s : slots)
    if (s.x == x) return s.v;
  Slot& s = slots[older];
  older = 1 - older;
  s = {x, moderate_angle_sincos(x)};
  return s.v;
}

DrumKinematics::CentreChange DrumKinematics::centre_change(double t0, double tau) const {
  const SinCos launch = remembered_sincos(omega_ * t0);
  const double s0 = launch.sin, c0 = launch.cos;
  const SinCos half = moderate_angle_sincos(0.5 * omega_ * tau);
  const double sh = half.sin, ch = half.cos;
  const double c_mid = c0 * ch - s0 * sh;                                   // cos omega (t0 + tau/2)
  const double c_end = c0 * (ch * ch - sh * sh) - s0 * (2 * sh * ch);       // cos omega (t0 + tau)
  const double theta0 = eps_ * s0, d = 2 * eps_ * c_mid * sh;
  const double mid = theta0 + 0.5 * d;
  const SinCos m = small_angle_sincos(mid), h = small_angle_sincos(0.5 * d);
  const double sm = m.sin, cm = m.cos, sd = h.sin, cd = h.cos;
  const double s_end = sm * cd + cm * sd, c_end_theta = cm * cd - sm * sd;  // of theta(t0 + tau)
  const double rate = eps_ * omega_ * c_end;
  return {{-2 * R_ * sm * sd, 2 * R_ * cm * sd}, theta0, d, {-R_ * rate * s_end, R_ * rate * c_end_theta}};
}

WallAngles DrumKinematics::angles(const DrumMotion& m, double psi) const {
  const SinCos wall = remembered_sincos(psi);
  const double c = wall.cos, s = wall.sin;
  const SinCos th = small_angle_sincos(m.theta);
  return {c, s, c * th.cos - s * th.sin, s * th.cos + c * th.sin};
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
