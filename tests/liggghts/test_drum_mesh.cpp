// The exported drum mesh (liggghts/drum_mesh.hpp) against dem_lite's own plate wall: every
// facet lies on one of PlateWall's planes, its normal points into the drum, and together they
// span the axial length.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "dem_lite/walls.hpp"
#include "liggghts/drum_mesh.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat;

TEST_CASE("drum_stl: 2N facets on dem_lite's plate planes, inward normals by their winding, spanning [0, L]") {
  const double R = 0.1, L = 0.05;
  const int N = 12;
  std::istringstream in(liggghts::drum_stl(R, L, N));
  std::string word;
  std::vector<dem::Vec3> v;
  std::vector<dem::Vec3> normals;
  while (in >> word) {
    if (word == "normal") {
      dem::Vec3 n;
      in >> n.x >> n.y >> n.z;
      normals.push_back(n);
    } else if (word == "vertex") {
      dem::Vec3 p;
      in >> p.x >> p.y >> p.z;
      v.push_back(p);
    }
  }
  REQUIRE(normals.size() == 2u * N);
  REQUIRE(v.size() == 6u * N);
  dem::PlateWall wall(R, N);
  dem::DrumState rest;
  rest.R = R;
  double zmin = 1, zmax = -1;
  for (int f = 0; f < 2 * N; ++f) {
    const dem::Vec3 a = v[3 * f], b = v[3 * f + 1], c = v[3 * f + 2];
    // The winding's normal is the stated one, and it points toward the drum centre.
    const dem::Vec3 w = cross(b - a, c - a);
    const dem::Vec3 n = (1.0 / norm(w)) * w;
    CHECK_NEAR(n.x, normals[f].x, 0.0, 1e-12);
    CHECK_NEAR(n.y, normals[f].y, 0.0, 1e-12);
    const dem::Vec3 centroid = (1.0 / 3.0) * (a + b + c);
    CHECK(dot(n, dem::Vec3{R, 0, 0} - centroid) > 0);
    // Points just inside each facet are at PlateWall distance 1 mm.
    for (const dem::Vec3& p : {a, b, c}) {
      const dem::Vec3 q = p + 0.1 * (centroid - p) + 1e-3 * n;
      CHECK_NEAR(wall.distance(q, rest), 1e-3, 0.0, 1e-12);
      zmin = std::min(zmin, p.z);
      zmax = std::max(zmax, p.z);
    }
  }
  CHECK(zmin == 0.0);
  CHECK(zmax == L);
}

TEST_CASE("drum_polygon_plates: the plate wall keeps its N, the cylinder's corners stand at most 1e-3 d outside R") {
  dem::DemConfig cfg;
  cfg.wall = dem::WallKind::Plates;
  cfg.plates = 40;
  CHECK(liggghts::drum_polygon_plates(cfg) == 40);
  cfg.wall = dem::WallKind::Cylinder;
  const int n = liggghts::drum_polygon_plates(cfg);
  const double sag = cfg.R * (1 / std::cos(std::numbers::pi / n) - 1);
  CHECK(sag <= liggghts::kCylinderSagitta * cfg.contact_diameter());
  const double coarser = cfg.R * (1 / std::cos(std::numbers::pi / (n - 1)) - 1);
  CHECK(coarser > liggghts::kCylinderSagitta * cfg.contact_diameter());
}
