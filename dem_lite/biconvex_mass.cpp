#include "dem_lite/biconvex_mass.hpp"

#include <numbers>

namespace vibrocoat::dem {

BiconvexMass biconvex_mass(const BiconvexGeometry& g, double density) {
  const double pi = std::numbers::pi;
  const double rb = g.band_radius(), hb = g.band_half_thickness(), rc = g.cap_radius();
  // Upper cap in v = depth below its apex, v in [0, h_c]: a^2 = v (2 R_c - v), z = H - v with
  // H = h_b + h_c (this form keeps its precision when R_c >> h_c).
  const double h = g.cap_height, hz = g.half_thickness();
  const double h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
  const double cap_a2 = rc * h2 - h3 / 3.0;                                   // Int a^2 dv
  const double cap_a4 = 4.0 * rc * rc * h3 / 3.0 - rc * h4 + h5 / 5.0;        // Int a^4 dv
  const double cap_a2z2 = rc * hz * hz * h2 - (4.0 * rc * hz + hz * hz) * h3 / 3.0 +
                          (rc + hz) * h4 / 2.0 - h5 / 5.0;                     // Int a^2 z^2 dv

  const double v_cyl = pi * rb * rb * 2.0 * hb;
  BiconvexMass m;
  m.volume = v_cyl + 2.0 * pi * cap_a2;
  m.mass = density * m.volume;
  m.i_axial = density * (0.5 * v_cyl * rb * rb + 2.0 * 0.5 * pi * cap_a4);
  m.i_transverse = density * (v_cyl * (3.0 * rb * rb + 4.0 * hb * hb) / 12.0 +
                              2.0 * pi * (0.25 * cap_a4 + cap_a2z2));
  return m;
}

}  // namespace vibrocoat::dem
