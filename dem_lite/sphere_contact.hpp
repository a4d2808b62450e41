/// The same contact contract as biconvex_contact.hpp for spheres of radius r (the equal-volume
/// sphere of a tablet, the cheap shape): exact closed forms, features "sphere-...".
#pragma once
#include <limits>

#include "dem_lite/biconvex_contact.hpp"

namespace vibrocoat::dem {

/// Sphere at xa against sphere at xb (both radius r).
inline ContactGeometry sphere_pair(double r, const Vec3& xa, const Vec3& xb) {
  ContactGeometry c;
  const Vec3 d = xb - xa;
  const double dist = norm(d);
  c.normal = dist > 0 ? (1.0 / dist) * d : Vec3{0, 0, 1};
  c.overlap = 2.0 * r - dist;
  c.point = 0.5 * (xa + xb);
  c.feature_a = c.feature_b = Feature::Sphere;
  c.radius_a = c.radius_b = r;
  return c;
}
/// Sphere against the plane through `origin` with unit `up` (solid below).
inline ContactGeometry sphere_plane(double r, const Vec3& x, const Vec3& origin, const Vec3& up) {
  ContactGeometry c;
  c.normal = -up;
  c.overlap = r - dot(up, x - origin);
  c.point = x - (r - 0.5 * c.overlap) * up;
  c.feature_a = Feature::Sphere;
  c.feature_b = Feature::Plane;
  c.radius_a = r;
  c.radius_b = std::numeric_limits<double>::infinity();
  return c;
}
/// Sphere inside the cylinder of radius R about the axis through `centre` along unit `axis`.
inline ContactGeometry sphere_cylinder(double r, const Vec3& x, const Vec3& centre,
                                       const Vec3& axis, double radius) {
  ContactGeometry c;
  const Vec3 w = (x - centre) - dot(x - centre, axis) * axis;
  const double rho = norm(w);
  c.normal = rho > 0 ? (1.0 / rho) * w : Vec3{1, 0, 0};
  c.overlap = rho + r - radius;
  c.point = x + (r - 0.5 * c.overlap) * c.normal;
  c.feature_a = Feature::Sphere;
  c.feature_b = Feature::Cylinder;
  c.radius_a = r;
  c.radius_b = -radius;
  return c;
}

}  // namespace vibrocoat::dem
