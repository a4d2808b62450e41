/// Rotation of a symmetric top (the biconvex tablet: principal moments I1 = I2 transverse, I3
/// axial about body z), state = unit quaternion q (body -> world) and world-frame angular
/// momentum L.
///
/// Integrator: Strang splitting of the rotational Hamiltonian, as LAMMPS's NO_SQUISH scheme
/// (Miller, Eleftheriou, Pattnaik, Ndirango, Newns, Martyna 2002, J. Chem. Phys. 116 8649; fix
/// rigid/nve): half kick of L by the torque, a free-rotation drift over dt, half kick. NO_SQUISH
/// splits the free drift of an asymmetric body into five sub-rotations; for a symmetric top the
/// free flow has a closed form (Dullweber, Leimkuhler, McLachlan 1997, J. Chem. Phys. 107 5840),
/// so the drift here is exact:
///   q(t) = R_world(L / |L|, |L| t / I1)  q0  R_body(z, L_z^body (1/I3 - 1/I1) t),
/// the rotation about the fixed L at |L| / I1 composed with the spin about the body axis.
/// The scheme is second order, symplectic and time-reversible (the kick-drift-kick of velocity
/// Verlet, with which it shares the force evaluations); it conserves |q| = 1 up to round-off
/// (products of unit quaternions; renormalised every step by a Newton step for 1 / |q|) and, torque free, is exact.
/// Johnson, Williams & Cook (2008, Int. J. Numer. Meth. Engng 74 1303) compare quaternion schemes
/// for particle methods; LAMMPS's fix nve/asphere instead updates q by a Richardson iteration.
/// The splitting is chosen because it is symplectic, needs one force evaluation per step and is
/// exact for the free symmetric top, so the only error is the O(dt^2) of the torque splitting.
#pragma once
#include <cmath>

#include "dem_lite/quaternion.hpp"
#include "dem_lite/vec3.hpp"

namespace vibrocoat::dem {

/// The principal moments of a symmetric top and their inverses (the per-step arithmetic
/// multiplies: a division costs as much as a dozen multiplications).
struct TopInertia {
  double transverse = 1, axial = 1;          // I1 = I2, I3 (kg m^2)
  double inv_transverse = 1, inv_axial = 1;  // 1 / I1, 1 / I3
  TopInertia() = default;
  TopInertia(double i1, double i3)
      : transverse(i1), axial(i3), inv_transverse(1.0 / i1), inv_axial(1.0 / i3) {}
};

/// World-frame angular velocity of a symmetric top with unit symmetry axis `axis` (world frame):
/// the inverse inertia tensor is (1 / I1)(1 - a a^T) + (1 / I3) a a^T, so
///   omega = L / I1 + (1 / I3 - 1 / I1) (L . a) a,
/// the same as q (I^-1 (q* L q)) q* with a = body_z(q), in two dot products instead of two
/// quaternion rotations (the step keeps each tablet's axis).
inline Vec3 top_angular_velocity(const Vec3& axis, const Vec3& L, const TopInertia& in) {
  return in.inv_transverse * L + ((in.inv_axial - in.inv_transverse) * dot(L, axis)) * axis;
}
inline Vec3 top_angular_velocity(const Quat& q, const Vec3& L, const TopInertia& in) {
  return top_angular_velocity(body_z(q), L, in);
}

/// The per-step rotations' angles are tiny (|omega| dt ~ 1e-4): below |angle / 2| = x = 1e-2
/// the Taylor series of cos x and sin(x) / x to x^8 (remainders below 1e-24, far under the
/// rounding) replace the library's sin and cos; Horner form with constant coefficients.
inline double step_cos(double x2) {
  constexpr double c4 = 1.0 / 24, c6 = 1.0 / 720, c8 = 1.0 / 40320;
  return 1.0 - x2 * (0.5 - x2 * (c4 - x2 * (c6 - x2 * c8)));
}
inline double step_sinc(double x2) {
  constexpr double s3 = 1.0 / 6, s5 = 1.0 / 120, s7 = 1.0 / 5040, s9 = 1.0 / 362880;
  return 1.0 - x2 * (s3 - x2 * (s5 - x2 * (s7 - x2 * s9)));
}
/// axis_angle for a per-step rotation: by the series below |angle / 2| = 1e-2.
inline Quat step_axis_angle(const Vec3& axis, double angle) {
  const double x = 0.5 * angle, x2 = x * x;
  if (!(std::abs(x) < 1e-2)) return axis_angle(axis, angle);
  const double s = x * step_sinc(x2);
  return {step_cos(x2), s * axis.x, s * axis.y, s * axis.z};
}

/// q / |q| for a q within rounding of unit length: one Newton step for 1 / sqrt(|q|^2) from 1,
/// exact to rounding there (the error is 3/8 (|q|^2 - 1)^2) and free of sqrt and division.
inline Quat renormalized(const Quat& q) {
  const double s = 1.5 - 0.5 * (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {s * q.w, s * q.x, s * q.y, s * q.z};
}

/// The exact torque-free motion of the symmetric top over `dt` at constant L (renormalised), from
/// orientation q with unit axis `axis` = body_z(q). The precession quaternion is
/// (cos x, sin(x) / x * k L) with x = k |L|, k = dt / (2 I1): no square root or division at the
/// per-step angles; the body-frame spin rate L_z^body (1/I3 - 1/I1) takes L_z^body = L . axis.
inline Quat top_free_rotation(const Quat& q, const Vec3& axis, const Vec3& L, double dt,
                              const TopInertia& in) {
  const double k = 0.5 * dt * in.inv_transverse, x2 = dot(L, L) * k * k;
  if (x2 == 0) return q;
  Quat precess;
  if (x2 < 1e-4) {
    const double s = k * step_sinc(x2);
    precess = {step_cos(x2), s * L.x, s * L.y, s * L.z};
  } else {
    const double l = norm(L);
    precess = axis_angle((1.0 / l) * L, 2.0 * k * l);
  }
  const Quat spin =
      step_axis_angle({0, 0, 1}, dot(L, axis) * (in.inv_axial - in.inv_transverse) * dt);
  return renormalized(precess * q * spin);  // a product of unit quaternions
}

/// Rotational kinetic energy L . omega / 2.
inline double top_kinetic_energy(const Quat& q, const Vec3& L, const TopInertia& in) {
  return 0.5 * dot(L, top_angular_velocity(q, L, in));
}

}  // namespace vibrocoat::dem
