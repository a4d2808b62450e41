/// Kinematics and contact forces of a point tablet on the wall of the rocking drum, in the
/// conventions of MODEL.md (derived there, not taken from the article's Eqs. 11-37, which carry
/// sign errors):
///   theta(t) = (a/R) sin(omega t) about the pivot P (origin), drum centre at (R, 0) in the drum
///   frame, wall point X(psi) = C + R (sin psi, -cos psi), inward normal n = (-sin psi, cos psi),
///   tangent t = (cos psi, sin psi).
/// All forces are per unit mass (m/s^2). With a fixed drum-frame point X the inertial
/// acceleration is (theta'' J - theta'^2) X, so the wall must supply
///   N_rest = R theta'' cos psi + R theta'^2 (1 + sin psi) + g cos(psi + theta)
///   F_rest = R theta'' (1 + sin psi) - R theta'^2 cos psi + g sin(psi + theta)
/// (normal and tangential), and a body sliding with dpsi/dt = w needs
///   N_slide = N_rest + 2 R theta' w + R w^2      (Coriolis and centripetal, MODEL.md items 2-3)
///   R dw/dt = f_friction - F_rest.
#pragma once
#include <cmath>

namespace vibrocoat::hybrid::models {

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// Counter-clockwise rotation by angle `th`.
inline Vec2 rotate(Vec2 a, double th) {
  const double c = std::cos(th), s = std::sin(th);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}
/// k x a (rotation by +90 degrees).
inline Vec2 perp(Vec2 a) { return {-a.y, a.x}; }

/// sin and cos of a small angle (the drum's theta and its changes, |x| <= eps): Taylor
/// polynomials to x^9 and x^10 where |x| <= 0.1 (truncation below 3e-18 relative, under half an
/// ulp), the library's otherwise. A fifth of a libm sincos.
struct SinCos {
  double sin = 0, cos = 1;
};
inline SinCos small_angle_sincos(double x) {
  if (!(std::fabs(x) <= 0.1)) return {std::sin(x), std::cos(x)};
  const double x2 = x * x;
  const double s = x * (1 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880)))));
  const double c = 1 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800)))));
  return {s, c};
}

/// sin and cos of a moderate angle (|x| <= 1e5: the drum's phases omega t and half flight
/// phases): x reduced to r in [-pi/4, pi/4] by a two-part pi/2 (Cody-Waite: k pi/2 to 86 bits),
/// Taylor polynomials to r^17 and r^16 (truncation below 1e-19), within 1 ulp of the
/// correctly rounded values like libm's; the library's beyond 1e5. A third of a libm sincos.
inline SinCos moderate_angle_sincos(double x) {
  if (!(std::fabs(x) <= 1e5)) return {std::sin(x), std::cos(x)};
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // pi/2, first 33 bits
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  const double k = std::nearbyint(x * kTwoOverPi);
  const double r = (x - k * kPio2Hi) - k * kPio2Lo, z = r * r;
  const double s = r + r * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 +
                   z * (-1.0 / 39916800 + z * (1.0 / 6227020800 + z * (-1.0 / 1307674368000 +
                   z * (1.0 / 355687428096000))))))));
  const double c = 1 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 +
                   z * (-1.0 / 3628800 + z * (1.0 / 479001600 + z * (-1.0 / 87178291200 +
                   z * (1.0 / 20922789888000))))))));
  switch (static_cast<long long>(k) & 3) {
    case 0: return {s, c};
    case 1: return {c, -s};
    case 2: return {-s, -c};
    default: return {-c, s};
  }
}

/// Counter-clockwise rotation by the angle whose sin and cos are `r`.
inline Vec2 rotate(Vec2 a, SinCos r) { return {r.cos * a.x - r.sin * a.y, r.sin * a.x + r.cos * a.y}; }

/// sin and cos of x, remembered for the last two x per thread: the rest angle psi and the
/// launch phase omega t_launch are constant along a segment yet needed at every guard sample.
SinCos remembered_sincos(double x);

/// theta and its first three time derivatives at one instant (one sin/cos pair).
struct DrumMotion {
  double theta = 0, rate = 0, accel = 0, jerk = 0;
};

/// The trigonometry of a wall point psi at one instant: cos and sin of psi and of psi + theta
/// (one sincos each), shared by N, F, their rates and slopes.
struct WallAngles {
  double cos_psi = 1, sin_psi = 0, cos_abs = 1, sin_abs = 0;  // abs: psi + theta
};

class DrumKinematics {
 public:
  DrumKinematics(double R, double a_over_R, double Fr, double g);

  double R() const { return R_; }
  double g() const { return g_; }
  double eps() const { return eps_; }      // a/R = theta_max
  double omega() const { return omega_; }  // sqrt(Fr g / a)
  double period() const { return period_; }
  double Fr() const { return Fr_; }

  double theta(double t) const { return eps_ * std::sin(omega_ * t); }
  double theta_dot(double t) const { return eps_ * omega_ * std::cos(omega_ * t); }
  double theta_ddot(double t) const { return -eps_ * omega_ * omega_ * std::sin(omega_ * t); }
  double theta_dddot(double t) const {
    return -eps_ * omega_ * omega_ * omega_ * std::cos(omega_ * t);
  }

  /// Drum-frame point of the wall at psi, and the drum centre (R, 0).
  Vec2 wall_point(double psi) const { return {R_ + R_ * std::sin(psi), -R_ * std::cos(psi)}; }
  /// Inertial position of the drum centre at time t.
  Vec2 centre(double t) const { const double th = theta(t); return {R_ * std::cos(th), R_ * std::sin(th)}; }
  /// The drum's motion from t0 to t0 + tau (a flight): C(t0 + tau) - C(t0) and theta's change
  /// without cancellation (theta's change is 2 eps cos(omega (t0 + tau/2)) sin(omega tau/2)),
  /// and the centre's velocity at t0 + tau; the launch phase's sincos remembered, the half
  /// flight phase's by moderate_angle_sincos, the small angles by polynomials and addition.
  struct CentreChange {
    Vec2 d;
    double theta0 = 0;       // theta(t0)
    double theta = 0;        // theta(t0 + tau) - theta(t0)
    Vec2 velocity;           // C'(t0 + tau)
  };
  CentreChange centre_change(double t0, double tau) const;
  Vec2 centre_velocity(double t) const { return centre_velocity(t, theta(t)); }
  /// The same where theta(t) is known.
  Vec2 centre_velocity(double t, double theta_t) const {
    const double w = theta_dot(t);
    return {-R_ * w * std::sin(theta_t), R_ * w * std::cos(theta_t)};
  }
  /// Inertial velocity of the drum's material point at inertial position x.
  Vec2 frame_velocity(double t, Vec2 x) const { return theta_dot(t) * perp(x); }

  /// Polar angle about C of a drum-frame point (MODEL.md psi).
  double psi_of(Vec2 drum_point) const { return std::atan2(drum_point.x - R_, -drum_point.y); }

  DrumMotion motion(double t) const {
    const SinCos phase = moderate_angle_sincos(omega_ * t);
    const double s = phase.sin, c = phase.cos, w = omega_;
    return {eps_ * s, eps_ * w * c, -eps_ * w * w * s, -eps_ * w * w * w * c};
  }

  WallAngles angles(const DrumMotion& m, double psi) const;
  double normal_rest(const DrumMotion& m, const WallAngles& a) const;
  double tangential_rest(const DrumMotion& m, const WallAngles& a) const;
  double normal_rest_rate(const DrumMotion& m, const WallAngles& a) const;
  double tangential_rest_rate(const DrumMotion& m, const WallAngles& a) const;
  /// d/dpsi of N_rest and F_rest at fixed t.
  double normal_rest_slope(const DrumMotion& m, const WallAngles& a) const;
  double tangential_rest_slope(const DrumMotion& m, const WallAngles& a) const;
  double normal_rest(const DrumMotion& m, double psi) const { return normal_rest(m, angles(m, psi)); }
  double tangential_rest(const DrumMotion& m, double psi) const {
    return tangential_rest(m, angles(m, psi));
  }
  double normal_rest_rate(const DrumMotion& m, double psi) const {
    return normal_rest_rate(m, angles(m, psi));
  }
  double tangential_rest_rate(const DrumMotion& m, double psi) const {
    return tangential_rest_rate(m, angles(m, psi));
  }
  double normal_rest_slope(const DrumMotion& m, double psi) const {
    return normal_rest_slope(m, angles(m, psi));
  }
  double tangential_rest_slope(const DrumMotion& m, double psi) const {
    return tangential_rest_slope(m, angles(m, psi));
  }
  double normal_rest(double t, double psi) const { return normal_rest(motion(t), psi); }
  double tangential_rest(double t, double psi) const { return tangential_rest(motion(t), psi); }
  double normal_rest_rate(double t, double psi) const { return normal_rest_rate(motion(t), psi); }
  double tangential_rest_rate(double t, double psi) const {
    return tangential_rest_rate(motion(t), psi);
  }
  double normal_slide(const DrumMotion& m, const WallAngles& a, double w) const {
    return normal_rest(m, a) + 2 * R_ * m.rate * w + R_ * w * w;
  }
  double normal_slide(const DrumMotion& m, double psi, double w) const {
    return normal_slide(m, angles(m, psi), w);
  }
  double normal_slide(double t, double psi, double w) const { return normal_slide(motion(t), psi, w); }

 private:
  double R_, eps_, Fr_, g_, omega_, period_;
};

}  // namespace vibrocoat::hybrid::models
