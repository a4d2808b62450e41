/// Fine (exact) contact detection for biconvex tablets (biconvex_geometry.hpp): tablet-tablet,
/// tablet-plane and tablet-cylinder (the inside of the drum wall).
///
/// Contract, the same for every feature pair:
///  - `overlap` is the penetration depth: the minimum translation distance that separates the
///    two bodies; a separated pair has overlap <= 0 (minus the distance where the method
///    computes it, e.g. for the plane and the cylinder).
///  - `normal` is the unit direction of that translation, from A toward B (tablet-tablet) or from
///    the tablet toward the wall; moving B by overlap * normal (or A by -overlap * normal)
///    separates them.
///  - `point` is the contact point (midway between the two deepest points), `point_unique` false
///    where it is not unique (face on face, band on band parallel: then the centre of the contact
///    patch is given).
///  - `feature` names the pair of surface features in contact, `radius_a` / `radius_b` the radii
///    of curvature the Hertz law uses there (infinity for a flat face, 0 for an edge is never
///    returned: the rim's curvature is taken as documented in the implementation).
#pragma once
#include <string>

#include "dem_lite/biconvex_geometry.hpp"
#include "dem_lite/quaternion.hpp"
#include "dem_lite/vec3.hpp"

namespace vibrocoat::dem {

/// A rigid body's pose: centroid (m) and the unit quaternion body -> world.
struct Pose {
  Vec3 x;
  Quat q;
};

/// Surface features of a biconvex tablet: the two caps, the cylindrical band, the rim (the
/// circle where a cap meets the band), flat walls (plane, plate) or the concave cylinder, and the
/// sphere of the cheap shape (sphere_contact.hpp).
enum class Feature { Cap, Band, Rim, Plane, Cylinder, Sphere };
std::string feature_name(Feature f);

struct ContactGeometry {
  double overlap = 0;                 // m, > 0 in contact
  Vec3 normal{0, 0, 1};               // unit, A -> B (or tablet -> wall)
  Vec3 point;                         // world frame
  bool point_unique = true;
  Feature feature_a = Feature::Cap, feature_b = Feature::Cap;
  double radius_a = 0, radius_b = 0;  // radii of curvature at the contact (m; inf = flat)
  /// "cap-rim", "band-plane", ...
  std::string feature() const { return feature_name(feature_a) + "-" + feature_name(feature_b); }
};

/// Tablet A against tablet B (same geometry).
ContactGeometry biconvex_pair(const BiconvexGeometry& g, const Pose& a, const Pose& b);
/// Tablet against the plane through `origin` with unit `up` normal, the solid on the -up side.
ContactGeometry biconvex_plane(const BiconvexGeometry& g, const Pose& a, const Vec3& origin,
                               const Vec3& up);
/// Tablet inside the cylinder of radius `radius` about the axis through `centre` along unit
/// `axis` (the solid outside); the normal points outward, from the tablet toward the wall.
ContactGeometry biconvex_cylinder(const BiconvexGeometry& g, const Pose& a, const Vec3& centre,
                                  const Vec3& axis, double radius);

}  // namespace vibrocoat::dem
