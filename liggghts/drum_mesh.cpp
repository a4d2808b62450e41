#include "liggghts/drum_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace vibrocoat::liggghts {

int drum_polygon_plates(const dem::DemConfig& cfg) {
  if (cfg.wall == dem::WallKind::Plates) return cfg.plates;
  // R (1 / cos x - 1) = s  ->  x = acos(R / (R + s)), N = ceil(pi / x).
  const double s = kCylinderSagitta * cfg.contact_diameter();
  const double x = std::acos(cfg.R / (cfg.R + s));
  return std::max(96, static_cast<int>(std::ceil(std::numbers::pi / x)));
}

std::string drum_stl(double R, double length, int plates) {
  const double pi = std::numbers::pi;
  const double rv = R / std::cos(pi / plates);  // corners of plates tangent to the circle R
  std::string out = "solid drum\n";
  char buf[512];
  auto corner = [&](double psi, double& x, double& y) {
    x = R + rv * std::sin(psi);
    y = -rv * std::cos(psi);
  };
  for (int k = 0; k < plates; ++k) {
    const double psi = 2 * pi * k / plates;
    double ax, ay, bx, by;
    corner(psi - pi / plates, ax, ay);
    corner(psi + pi / plates, bx, by);
    const double nx = -std::sin(psi), ny = std::cos(psi);  // inward normal (MODEL.md)
    // Two triangles A0 BL B0 and A0 AL BL, counter-clockwise seen from inside the drum.
    const double tri[2][3][3] = {{{ax, ay, 0}, {bx, by, length}, {bx, by, 0}},
                                 {{ax, ay, 0}, {ax, ay, length}, {bx, by, length}}};
    for (const auto& t : tri) {
      std::snprintf(buf, sizeof buf, "facet normal %.17g %.17g 0\nouter loop\n", nx, ny);
      out += buf;
      for (const auto& v : t) {
        std::snprintf(buf, sizeof buf, "vertex %.17g %.17g %.17g\n", v[0], v[1], v[2]);
        out += buf;
      }
      out += "endloop\nendfacet\n";
    }
  }
  out += "endsolid drum\n";
  return out;
}

}  // namespace vibrocoat::liggghts
