/// Mass properties of the biconvex tablet (biconvex_geometry.hpp) in closed form: a symmetric
/// top. The body is a cylinder of radius r_b and height 2 h_b plus two spherical caps of height
/// h_c cut from balls of radius R_c; integrating thin disks of radius a(z) along the axis,
///   V = pi r_b^2 2 h_b + 2 pi Int a^2 dz,
///   I_axial = rho [pi r_b^4 h_b + 2 (pi / 2) Int a^4 dz],
///   I_transverse = rho [m_cyl (3 r_b^2 + (2 h_b)^2) / 12 / rho + 2 pi Int a^2 (a^2 / 4 + z^2) dz],
/// with a^2 = R_c^2 - (z + d)^2 on the upper cap z in [h_b, h_b + h_c] (ball centred at -d; computed in the depth below the apex). The
/// centroid is at the origin by the body's symmetry about z = 0, so the body frame is principal.
#pragma once
#include "dem_lite/biconvex_geometry.hpp"

namespace vibrocoat::dem {

struct BiconvexMass {
  double volume = 0;        // m^3
  double mass = 0;          // kg
  double i_axial = 0;       // kg m^2, about the symmetry axis (body z)
  double i_transverse = 0;  // kg m^2, about any axis through the centroid perpendicular to z
};

/// Mass and principal moments of inertia of the tablet of density `density` (kg/m^3; Table I:
/// 1210).
BiconvexMass biconvex_mass(const BiconvexGeometry& g, double density);

}  // namespace vibrocoat::dem
