// Ray casting against analytic shadows: a sphere's and a biconvex tablet's projected areas in a
// uniform parallel beam, the cap/band split, full shadowing, and the grid walk against brute force.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "coating/ray_cast.hpp"
#include "coating/spray.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::coating;
using vibrocoat::dem::BiconvexGeometry;

namespace {

struct BeamCount {
  long rays = 0, hits = 0, cap = 0, band = 0;
  std::vector<long> per_tablet;
};

/// A parallel beam along -y from y = 1 over the square [-h, h]^2 (x, z) about (cx, cz): a jittered
/// m x m grid of rays (one uniform point per cell), so each ray stands for the area (2h / m)^2.
BeamCount parallel_beam(const BedView& bed, double cx, double cz, double h, int m) {
  const RayGrid grid(bed, -1, 1, -1, 1);
  BeamCount c;
  c.per_tablet.assign(bed.n, 0);
  const double w = 2 * h / m;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      const std::uint64_t key = static_cast<std::uint64_t>(a) * 100003u + b;
      const double jx = unit_double(splitmix64(2 * key)), jz = unit_double(splitmix64(2 * key + 1));
      const Vec3 o{cx - h + (a + jx) * w, 1.0, cz - h + (b + jz) * w};
      const FirstHit f = grid.first_hit(o, {0, -1, 0}, 10.0);
      ++c.rays;
      if (f.index < 0) continue;
      ++c.hits;
      ++c.per_tablet[f.index];
      if (f.surface == Surface::Cap) ++c.cap;
      if (f.surface == Surface::Band) ++c.band;
    }
  return c;
}

/// The circular segment of a circle of radius r cut off at height hc (chord at distance r - hc).
double segment_area(double r, double hc) {
  return r * r * std::acos((r - hc) / r) - (r - hc) * std::sqrt(2 * r * hc - hc * hc);
}

}  // namespace

TEST_SUITE("coating ray casting") {
  // Jittered sampling on a 400 x 400 grid: the area error comes from the ~2 pi r / w boundary
  // cells, each off by a uniform fraction: relative std ~ sqrt(0.1 perimeter cells) / area cells,
  // ~5e-4 here; 3e-3 is six of those.
  constexpr int kGrid = 400;
  constexpr double kAreaRel = 3e-3;

  TEST_CASE("one sphere receives its projected area fraction pi r^2 / A of a uniform beam") {
    const std::vector<double> x{0.01}, y{0.0}, z{0.02};
    BedView bed;
    bed.n = 1;
    bed.x = x.data();
    bed.y = y.data();
    bed.z = z.data();
    bed.radius = 0.004;
    const double h = 0.006;
    const BeamCount c = parallel_beam(bed, 0.01, 0.02, h, kGrid);
    const double share = static_cast<double>(c.hits) / c.rays;
    CHECK_NEAR(share, std::numbers::pi * 0.004 * 0.004 / (4 * h * h), kAreaRel, 0);
  }

  TEST_CASE(
      "biconvex tablet: face-on it shows pi r_b^2, all cap, edge-on its silhouette, band = 4 r_b "
      "h_b") {
    const BiconvexGeometry g;
    const std::vector<double> x{0.0}, y{0.0}, z{0.0};
    const double rb = g.band_radius(), hb = g.band_half_thickness(), hc = g.cap_height;
    const double h = 0.0065;  // the aperture's half side, larger than the tablet
    SUBCASE("face-on: the symmetry axis along the beam") {
      const std::vector<double> qw{std::cos(std::numbers::pi / 4)},
          qx{std::sin(std::numbers::pi / 4)}, qy{0}, qz{0};  // body z -> world -y
      BedView bed{1,         x.data(),  y.data(),        z.data(), qw.data(), qx.data(),
                  qy.data(), qz.data(), Shape::Biconvex, 0,        g,         0};
      const BeamCount c = parallel_beam(bed, 0, 0, h, kGrid);
      const double area = 4 * h * h;
      CHECK_NEAR(static_cast<double>(c.hits) / c.rays * area, std::numbers::pi * rb * rb, kAreaRel,
                 0);
      CHECK(c.band == 0);
      CHECK(c.cap == c.hits);
    }
    SUBCASE("edge-on: the symmetry axis across the beam (along x)") {
      const std::vector<double> qw{std::cos(std::numbers::pi / 4)}, qx{0},
          qy{std::sin(std::numbers::pi / 4)}, qz{0};  // body z -> world x
      BedView bed{1,         x.data(),  y.data(),        z.data(), qw.data(), qx.data(),
                  qy.data(), qz.data(), Shape::Biconvex, 0,        g,         0};
      const BeamCount c = parallel_beam(bed, 0, 0, h, kGrid);
      const double area = 4 * h * h, cell = area / c.rays;
      const double band = 4 * rb * hb, caps = 2 * segment_area(g.cap_radius(), hc);
      CHECK_NEAR(c.hits * cell, band + caps, kAreaRel, 0);
      CHECK_NEAR(c.band * cell, band, kAreaRel, 0);
      // The caps are thin slivers (perimeter large against area): a looser 2 %.
      CHECK_NEAR(c.cap * cell, caps, 2e-2, 0);
    }
  }

  TEST_CASE("two in line: the rear tablet receives nothing, the front one its full share") {
    const BiconvexGeometry g;
    SUBCASE("spheres") {
      const std::vector<double> x{0, 0}, y{0.02, 0}, z{0, 0};
      BedView bed;
      bed.n = 2;
      bed.x = x.data();
      bed.y = y.data();
      bed.z = z.data();
      bed.radius = 0.004;
      const BeamCount c = parallel_beam(bed, 0, 0, 0.006, 200);
      CHECK(c.per_tablet[1] == 0);
      CHECK(c.per_tablet[0] == c.hits);
      CHECK(c.hits > 0);
    }
    SUBCASE("biconvex tablets face-on, one behind the other on the beam axis") {
      const std::vector<double> x{0, 0}, y{0.01, 0}, z{0, 0};
      const double s = std::sin(std::numbers::pi / 4);
      const std::vector<double> qw{s, s}, qx{s, s}, qy{0, 0}, qz{0, 0};
      BedView bed{2,         x.data(),  y.data(),        z.data(), qw.data(), qx.data(),
                  qy.data(), qz.data(), Shape::Biconvex, 0,        g,         0};
      const BeamCount c = parallel_beam(bed, 0, 0, 0.0065, 200);
      CHECK(c.per_tablet[1] == 0);
      CHECK(c.hits > 0);
    }
  }

  TEST_CASE("the grid walk finds the same first tablet as testing every tablet (periodic bed)") {
    // 400 spheres scattered in a drum of R = 0.1, length 0.05 (overlaps allowed: a geometry test),
    // 3000 rays from a nozzle in all directions of a wide cone, through the periodic z boundary.
    const double R = 0.1, L = 0.05, r = 0.0047;
    std::vector<double> x, y, z;
    for (int i = 0; i < 400; ++i) {
      const double a = unit_double(splitmix64(3 * i)), b = unit_double(splitmix64(3 * i + 1)),
                   c = unit_double(splitmix64(3 * i + 2));
      const double rho = (R - r) * std::sqrt(a), phi = 2 * std::numbers::pi * b;
      x.push_back(R + rho * std::cos(phi));
      y.push_back(rho * std::sin(phi));
      z.push_back(c * L);
    }
    BedView bed;
    bed.n = 400;
    bed.x = x.data();
    bed.y = y.data();
    bed.z = z.data();
    bed.radius = r;
    bed.length = L;
    const RayGrid grid(bed, -r, 2 * R + r, -R - r, R + r);
    const Vec3 o{R, 0.06, 0.01};
    int agree = 0, hits = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vec3 u = cone_ray({0, -1, 0}, 1.2, 7, 0, k);
      const double tw = distance_to_drum_wall(o, u, R);
      const FirstHit a = grid.first_hit(o, u, tw), b = grid.first_hit_brute_force(o, u, tw);
      agree += a.index == b.index && a.t == b.t;
      hits += a.index >= 0;
    }
    CHECK(agree == 3000);
    CHECK(hits > 1000);
  }

  TEST_CASE("rays are uniform in solid angle inside the cone: mean cos(theta) is (1 + cos a) / 2") {
    // E[cos theta] over the cap of half angle a is (1 + cos a) / 2; 20000 draws of a uniform
    // variable of std (1 - cos a) / sqrt(12) give a standard error ~6e-4 of that: 4e-3 absolute.
    const double a = 0.5;
    const Vec3 axis{0.6, -0.8, 0};
    double s = 0, worst = 1;
    for (int k = 0; k < 20000; ++k) {
      const double c = dot(cone_ray(axis, a, 3, 11, k), axis);
      s += c;
      worst = std::min(worst, c);
    }
    CHECK_NEAR(s / 20000, 0.5 * (1 + std::cos(a)), 0, 4e-3 * (1 - std::cos(a)));
    CHECK(worst >= std::cos(a) - 1e-12);
  }
}
