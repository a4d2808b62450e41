/// The biconvex tablet (dem_lite/biconvex_geometry.hpp) as a multisphere clump for LIGGGHTS'
/// `fix particletemplate/multisphere`: a centre sphere and k rings of 6, 12, ..., 6k equal spheres
/// in the tablet's mid-plane (1, 7, 19, 37, 61 spheres), each sphere the largest inscribed at its
/// centre, so that no sphere protrudes and every contact lies on or inside the true tablet. The
/// ring radii maximise the covered volume (coordinate search). The clump misses the rest of the
/// tablet's volume (rim and cap edges); its mass and inertia are given to LIGGGHTS as the exact
/// tablet's (dem_lite/biconvex_mass.hpp), not the clump's.
///
/// Body frame as dem_lite's: symmetry axis = body z, centroid at the origin; ring j's sphere m sits
/// at angle 2 pi m / (6 j) from body x. The template's sphere order is this order (centre first),
/// which is also the order of a clump's atom ids in LIGGGHTS.
#pragma once
#include <vector>

#include "dem_lite/biconvex_geometry.hpp"
#include "dem_lite/vec3.hpp"

namespace vibrocoat::liggghts {

struct ClumpSphere {
  dem::Vec3 centre;  // body frame (m)
  double radius = 0;  // m
};

struct MultisphereTemplate {
  std::vector<ClumpSphere> spheres;
  std::vector<double> ring_radii;      // m, ring j's distance from the axis
  double covered_fraction = 0;         // union of the spheres / tablet volume
  double missing_fraction() const { return 1.0 - covered_fraction; }
};

/// Sphere counts the ring construction makes: 1 + 3 k (k + 1) for k = 0..4.
bool valid_sphere_count(int spheres);
/// Throws dem::ConfigError (key "export_spheres") for counts that are not 1, 7, 19, 37, 61.
MultisphereTemplate fit_multisphere(const dem::BiconvexGeometry& tablet, int spheres);

/// Radius of the largest sphere inside the tablet centred at distance rho from the axis in the
/// mid-plane: min(r_b - rho, R_c - sqrt(rho^2 + d^2)).
double inscribed_radius(const dem::BiconvexGeometry& tablet, double rho);

/// Volume of the union of `spheres` that lies inside the tablet, by the midpoint rule on a
/// cylindrical grid of `cells` cells per direction over the tablet (symmetric about z = 0).
double covered_volume(const dem::BiconvexGeometry& tablet, const std::vector<ClumpSphere>& spheres,
                      int cells);

}  // namespace vibrocoat::liggghts
