#include "liggghts/multisphere_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "dem_lite/config.hpp"

namespace vibrocoat::liggghts {

using dem::BiconvexGeometry;
using dem::Vec3;

bool valid_sphere_count(int spheres) {
  for (int k = 0; k <= 4; ++k)
    if (spheres == 1 + 3 * k * (k + 1)) return true;
  return false;
}

double inscribed_radius(const BiconvexGeometry& t, double rho) {
  return std::min(t.band_radius() - rho, t.cap_radius() - std::hypot(rho, t.cap_centre_offset()));
}

namespace {

std::vector<ClumpSphere> clump(const BiconvexGeometry& t, const std::vector<double>& rings) {
  std::vector<ClumpSphere> s{{{0, 0, 0}, inscribed_radius(t, 0)}};
  for (size_t j = 0; j < rings.size(); ++j) {
    const int count = 6 * static_cast<int>(j + 1);
    const double r = inscribed_radius(t, rings[j]);
    for (int m = 0; m < count; ++m) {
      const double a = 2 * std::numbers::pi * m / count;
      s.push_back({{rings[j] * std::cos(a), rings[j] * std::sin(a), 0}, r});
    }
  }
  return s;
}

}  // namespace

double covered_volume(const BiconvexGeometry& t, const std::vector<ClumpSphere>& spheres,
                      int cells) {
  // The templates are symmetric under z -> -z and turns by 60 degrees: one twelfth is integrated.
  const double rb = t.band_radius(), top = t.half_thickness(), rc = t.cap_radius();
  const double d = t.cap_centre_offset(), sector = std::numbers::pi / 3;
  const double dr = rb / cells, dz = top / cells, dp = sector / cells;
  double sum = 0;
  for (int iz = 0; iz < cells; ++iz) {
    const double z = (iz + 0.5) * dz;
    for (int ir = 0; ir < cells; ++ir) {
      const double rho = (ir + 0.5) * dr;
      if (rho * rho + (z + d) * (z + d) > rc * rc) continue;  // outside the upper cap's ball
      for (int ip = 0; ip < cells; ++ip) {
        const double p = (ip + 0.5) * dp;
        const Vec3 x{rho * std::cos(p), rho * std::sin(p), z};
        bool in = false;
        for (const auto& s : spheres) {
          const Vec3 u = x - s.centre;
          if (dot(u, u) <= s.radius * s.radius) {
            in = true;
            break;
          }
        }
        if (in) sum += rho;
      }
    }
  }
  return 12.0 * sum * dr * dz * dp;
}

MultisphereTemplate fit_multisphere(const BiconvexGeometry& t, int spheres) {
  if (!valid_sphere_count(spheres))
    throw dem::ConfigError("export_spheres",
                           "key 'export_spheres': value '" + std::to_string(spheres) +
                               "' is not allowed (allowed: 1, 7, 19, 37, 61: a centre sphere and "
                               "rings of 6, 12, ... spheres)");
  int k = 0;
  while (1 + 3 * k * (k + 1) != spheres) ++k;
  const double rb = t.band_radius();
  std::vector<double> rings(k);
  for (int j = 0; j < k; ++j) rings[j] = rb * (j + 1) / (k + 0.6);
  constexpr int kSearchCells = 40;  // coarse grid for the search, fine one for the result
  auto score = [&](const std::vector<double>& r) { return covered_volume(t, clump(t, r), kSearchCells); };
  double best = score(rings);
  for (double step = 0.1 * rb; step > 1e-3 * rb; step *= 0.5) {
    bool moved = true;
    while (moved) {
      moved = false;
      for (int j = 0; j < k; ++j)
        for (double sign : {1.0, -1.0}) {
          std::vector<double> trial = rings;
          trial[j] += sign * step;
          if (trial[j] <= 0 || inscribed_radius(t, trial[j]) <= 0.05 * rb) continue;
          const double v = score(trial);
          if (v > best) {
            best = v;
            rings = trial;
            moved = true;
          }
        }
    }
  }
  MultisphereTemplate out;
  out.ring_radii = rings;
  out.spheres = clump(t, rings);
  out.covered_fraction = covered_volume(t, out.spheres, 160) / t.volume();
  return out;
}

}  // namespace vibrocoat::liggghts
