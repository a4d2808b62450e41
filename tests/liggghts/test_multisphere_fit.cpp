// The multisphere fit of the biconvex tablet (liggghts/multisphere_fit.hpp): its volume
// quadrature against closed forms, the clumps against the tablet's own geometry, and the covered
// fractions against the Monte Carlo of scripts/bench_dem_liggghts.sh (dem_lite/RESULTS.md).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "dem_lite/config.hpp"
#include "liggghts/multisphere_fit.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat;
using liggghts::ClumpSphere;

namespace {

/// Inside the exact tablet (biconvex_geometry.hpp: cylinder and both cap balls).
bool inside_tablet(const dem::BiconvexGeometry& t, const dem::Vec3& p, double slack) {
  const double rho = std::hypot(p.x, p.y), d = t.cap_centre_offset(), rc = t.cap_radius();
  return rho <= t.band_radius() + slack && std::hypot(rho, p.z + d) <= rc + slack &&
         std::hypot(rho, p.z - d) <= rc + slack;
}

double ball(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

}  // namespace

TEST_CASE("covered_volume: one centred sphere and seven disjoint spheres give the sum of 4/3 pi r^3") {
  const dem::BiconvexGeometry t;
  // Midpoint rule on 160^3 cells of a 5.6 x 2.7 mm region: the indicator's boundary error is
  // ~ surface x cell / 2, about 0.1 % of these volumes.
  const double r0 = 0.9 * t.half_thickness();
  CHECK_NEAR(liggghts::covered_volume(t, {{{0, 0, 0}, r0}}, 160), ball(r0), 2e-3, 0.0);
  std::vector<ClumpSphere> seven{{{0, 0, 0}, 1e-3}};
  for (int m = 0; m < 6; ++m) {
    const double a = 2 * std::numbers::pi * m / 6;
    seven.push_back({{3.5e-3 * std::cos(a), 3.5e-3 * std::sin(a), 0}, 1e-3});
  }
  CHECK_NEAR(liggghts::covered_volume(t, seven, 160), 7 * ball(1e-3), 3e-3, 0.0);
}

TEST_CASE("fit_multisphere: spheres never leave the tablet, 19 cover more than 7, both at least the bench's Monte Carlo") {
  const dem::BiconvexGeometry t;
  double covered[2] = {0, 0};
  int k = 0;
  for (int n : {7, 19}) {
    const auto c = liggghts::fit_multisphere(t, n);
    REQUIRE(static_cast<int>(c.spheres.size()) == n);
    CHECK(c.spheres.front().centre.x == 0.0);  // template sphere 0 at the body origin
    // 200 points on each sphere's surface lie inside the tablet (to 1e-12 m).
    for (const auto& s : c.spheres)
      for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 10; ++j) {
          const double th = std::numbers::pi * (j + 0.5) / 10, ph = 2 * std::numbers::pi * i / 20;
          const dem::Vec3 p = s.centre + s.radius * dem::Vec3{std::sin(th) * std::cos(ph),
                                                              std::sin(th) * std::sin(ph), std::cos(th)};
          CHECK(inside_tablet(t, p, 1e-12));
        }
    covered[k++] = c.covered_fraction;
  }
  // scripts/bench_dem_liggghts.sh (Monte Carlo, 40 000 points, ring radii on a 0.05 r_b grid):
  // 0.704 (7) and 0.832 (19), each +-0.004 (binomial); the continuous search may only do better.
  CHECK(covered[0] >= 0.704 - 0.008);
  CHECK(covered[1] >= 0.832 - 0.008);
  CHECK(covered[1] > covered[0]);
  CHECK(covered[1] < 1.0);
}

TEST_CASE("fit_multisphere: a sphere count the rings cannot make is an error naming export_spheres") {
  const dem::BiconvexGeometry t;
  CHECK(liggghts::valid_sphere_count(37));
  CHECK_FALSE(liggghts::valid_sphere_count(8));
  try {
    liggghts::fit_multisphere(t, 8);
    FAIL("no error");
  } catch (const dem::ConfigError& e) {
    CHECK(e.key() == "export_spheres");
  }
}
