// Closed-form mass properties of the biconvex tablet against a Monte Carlo integration that
// shares no code with them (rejection sampling of the cylinder-and-two-balls membership test).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dem_lite/biconvex_mass.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::dem;

TEST_SUITE("dem_lite biconvex mass") {

TEST_CASE("volume matches the Table I hand value 438.29 mm^3 and the header's formula") {
  const BiconvexGeometry g;
  // pi 5.58^2 3.47 + 2 pi 1^2 (3 16.0682 - 1) / 3 mm^3 (spherical-cap volume, by hand).
  CHECK_NEAR(biconvex_mass(g, 1210).volume * 1e9, 438.293, 2e-6, 0.0);
  CHECK_NEAR(biconvex_mass(g, 1210).volume, g.volume(), 1e-14, 0.0);
  CHECK_NEAR(biconvex_mass(g, 1210).mass, 1210 * g.volume(), 1e-14, 0.0);
}

TEST_CASE("volume and principal moments agree with a 2e6-sample Monte Carlo within 5 standard errors") {
  for (const BiconvexGeometry g : {BiconvexGeometry{}, BiconvexGeometry{8e-3, 2e-3, 2.5e-3}}) {
    const double rho = 1210, rb = g.band_radius(), h = g.half_thickness();
    const double rc = g.cap_radius(), d = g.cap_centre_offset();
    const double box = (2 * rb) * (2 * rb) * (2 * h);
    std::mt19937_64 rng(20261215);
    std::uniform_real_distribution<double> ux(-rb, rb), uz(-h, h);
    const int n = 2'000'000;
    // Running sums of the three integrands f and f^2 (f = indicator times the weight).
    double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
      const double x = ux(rng), y = ux(rng), z = uz(rng), r2 = x * x + y * y;
      const bool in = r2 <= rb * rb && r2 + (z + d) * (z + d) <= rc * rc &&
                      r2 + (z - d) * (z - d) <= rc * rc;
      if (!in) continue;
      const double f[3] = {1.0, r2, y * y + z * z};
      for (int k = 0; k < 3; ++k) { s[k] += f[k]; s2[k] += f[k] * f[k]; }
    }
    double est[3], se[3];
    for (int k = 0; k < 3; ++k) {
      const double mean = s[k] / n, var = s2[k] / n - mean * mean;
      est[k] = box * mean;
      se[k] = box * std::sqrt(var / n);
    }
    const BiconvexMass m = biconvex_mass(g, rho);
    CHECK_NEAR(m.volume, est[0], 0.0, 5 * se[0]);
    CHECK_NEAR(m.i_axial, rho * est[1], 0.0, 5 * rho * se[1]);
    CHECK_NEAR(m.i_transverse, rho * est[2], 0.0, 5 * rho * se[2]);
    // The standard error is small enough for the check to mean something (< 0.2 %).
    CHECK(se[2] < 2e-3 * est[2]);
  }
}

TEST_CASE("a tablet with vanishing caps has the cylinder's moments") {
  // Cylinder: I_z = m r^2 / 2, I_x = m (3 r^2 + H^2) / 12 (textbook); cap height 1e-9 m leaves
  // O(1e-9 / 1e-3) relative change.
  const BiconvexGeometry g{11.16e-3, 3.47e-3, 1e-9};
  const BiconvexMass m = biconvex_mass(g, 1000);
  const double r = 5.58e-3, hh = 3.47e-3, mc = 1000 * std::numbers::pi * r * r * hh;
  CHECK_NEAR(m.i_axial, mc * r * r / 2, 2e-6, 0.0);
  CHECK_NEAR(m.i_transverse, mc * (3 * r * r + hh * hh) / 12, 2e-6, 0.0);
}

}
