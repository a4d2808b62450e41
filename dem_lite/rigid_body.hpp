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
/// (products of unit quaternions; renormalised every step) and, torque free, is exact.
/// Johnson, Williams & Cook (2008, Int. J. Numer. Meth. Engng 74 1303) compare quaternion schemes
/// for particle methods; LAMMPS's fix nve/asphere instead updates q by a Richardson iteration.
/// The splitting is chosen because it is symplectic, needs one force evaluation per step and is
/// exact for the free symmetric top, so the only error is the O(dt^2) of the torque splitting.
#pragma once
#include <cmath>

#include "dem_lite/quaternion.hpp"
#include "dem_lite/vec3.hpp"

namespace vibrocoat::dem {

/// World-frame angular velocity of a symmetric top: omega = q (I^-1 (q* L q)) q*.
inline Vec3 top_angular_velocity(const Quat& q, const Vec3& L, double i_transverse,
                                 double i_axial) {
  const Vec3 lb = rotate_inverse(q, L);
  return rotate(q, {lb.x / i_transverse, lb.y / i_transverse, lb.z / i_axial});
}

/// axis_angle for the per-step rotations, whose angles are tiny (|omega| dt ~ 1e-4): below
/// |angle / 2| = 1e-2 the Taylor series of sin and cos to x^9 / x^8 (remainders below 1e-24,
/// far under the rounding of x) instead of the library's sin and cos (an eighth of a step).
inline Quat step_axis_angle(const Vec3& axis, double angle) {
  const double x = 0.5 * angle, x2 = x * x;
  if (!(std::abs(x) < 1e-2)) return axis_angle(axis, angle);
  const double s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))));
  const double c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
  return {c, s * axis.x, s * axis.y, s * axis.z};
}

/// The exact torque-free motion of the symmetric top over `dt` at constant L (renormalised).
inline Quat top_free_rotation(const Quat& q, const Vec3& L, double dt, double i_transverse,
                              double i_axial) {
  const double l = norm(L);
  if (l == 0) return q;
  const double lz_body = rotate_inverse(q, L).z;
  const Quat precess = step_axis_angle((1.0 / l) * L, l * dt / i_transverse);
  const Quat spin = step_axis_angle({0, 0, 1}, lz_body * (1.0 / i_axial - 1.0 / i_transverse) * dt);
  return normalized(precess * q * spin);
}

/// Rotational kinetic energy L . omega / 2.
inline double top_kinetic_energy(const Quat& q, const Vec3& L, double i_transverse,
                                 double i_axial) {
  return 0.5 * dot(L, top_angular_velocity(q, L, i_transverse, i_axial));
}

}  // namespace vibrocoat::dem
