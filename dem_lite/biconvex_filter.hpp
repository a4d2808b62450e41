/// The article's enhanced intermediate contact detection (Ketterhagen et al., "Contact
/// Detection" section; after Kodam et al.): cheap exact filters in front of the fine detection
/// (biconvex_contact.hpp). A tablet lies inside three spheres: its bounding sphere (radius
/// bounding_radius() about the centroid) and its two cap balls (radius R_c about -/+ d on the
/// axis). Two tablets can touch only if every sphere of one meets every sphere of the other:
///   stage 1 (bounding spheres): 1 sphere-sphere check;
///   stage 2 (cap spheres): the 8 further checks (bounding-cap, cap-bounding, cap-cap).
/// A filter may pass a pair that does not touch, never reject one that does (touching counts as
/// meeting). The wall filters are the same idea: the bounding sphere, then both cap balls, must
/// reach the wall.
#pragma once
#include "dem_lite/biconvex_contact.hpp"

namespace vibrocoat::dem {

/// Where a candidate pair stops: rejected by the bounding spheres, rejected by the cap spheres,
/// or passed on to the fine detection.
enum class FilterStage { BoundingSphere, CapSpheres, Fine };

/// The cap balls' centres of a tablet at `p`: the upper cap's ball at x - d z, the lower's at x + d z.
struct CapCentres {
  Vec3 upper, lower;
};
inline CapCentres cap_centres(const TabletConstants& t, const Vec3& x, const Vec3& axis) {
  const Vec3 dz = t.d * axis;
  return {x - dz, x + dz};
}
inline CapCentres cap_centres(const TabletConstants& t, const Pose& p) {
  return cap_centres(t, p.x, body_z(p.q));
}

namespace detail {
inline bool spheres_meet(const Vec3& c1, double r1, const Vec3& c2, double r2) {
  const Vec3 d = c2 - c1;
  const double r = r1 + r2;
  return dot(d, d) <= r * r;
}
}  // namespace detail

/// Tablet-tablet filter on the centroids and unit axes; with `cap_stage` false only the bounding
/// spheres are checked (the article's baseline, Kodam et al.).
inline FilterStage biconvex_pair_filter(const TabletConstants& t, const Vec3& xa,
                                        const Vec3& axis_a, const Vec3& xb, const Vec3& axis_b,
                                        bool cap_stage = true) {
  const double rb = t.bounding, rc = t.rc;
  if (!detail::spheres_meet(xa, rb, xb, rb)) return FilterStage::BoundingSphere;
  if (!cap_stage) return FilterStage::Fine;
  const CapCentres ca = cap_centres(t, xa, axis_a), cb = cap_centres(t, xb, axis_b);
  using detail::spheres_meet;
  const bool all = spheres_meet(xa, rb, cb.upper, rc) && spheres_meet(xa, rb, cb.lower, rc) &&
                   spheres_meet(ca.upper, rc, xb, rb) && spheres_meet(ca.lower, rc, xb, rb) &&
                   spheres_meet(ca.upper, rc, cb.upper, rc) && spheres_meet(ca.upper, rc, cb.lower, rc) &&
                   spheres_meet(ca.lower, rc, cb.upper, rc) && spheres_meet(ca.lower, rc, cb.lower, rc);
  return all ? FilterStage::Fine : FilterStage::CapSpheres;
}
inline FilterStage biconvex_pair_filter(const TabletConstants& t, const Pose& a, const Pose& b,
                                        bool cap_stage = true) {
  return biconvex_pair_filter(t, a.x, body_z(a.q), b.x, body_z(b.q), cap_stage);
}

/// Tablet against the plane through `origin` with unit `up` (solid below): each sphere must
/// reach below the plane.
inline FilterStage biconvex_plane_filter(const TabletConstants& t, const Pose& a,
                                         const Vec3& origin, const Vec3& up, bool cap_stage = true) {
  if (dot(up, a.x - origin) > t.bounding) return FilterStage::BoundingSphere;
  if (!cap_stage) return FilterStage::Fine;
  const CapCentres c = cap_centres(t, a);
  const double rc = t.rc;
  return dot(up, c.upper - origin) <= rc && dot(up, c.lower - origin) <= rc ? FilterStage::Fine
                                                                            : FilterStage::CapSpheres;
}

/// Tablet inside the cylinder of radius `radius` about the axis through `centre` along unit
/// `axis`: each sphere must reach beyond the radius.
inline FilterStage biconvex_cylinder_filter(const TabletConstants& t, const Pose& a,
                                            const Vec3& centre, const Vec3& axis, double radius,
                                            bool cap_stage = true) {
  const auto reaches = [&](const Vec3& c, double r) {
    const Vec3 w = c - centre;
    const Vec3 radial = w - dot(w, axis) * axis;
    const double lim = radius - r;
    return lim <= 0 || dot(radial, radial) >= lim * lim;
  };
  if (!reaches(a.x, t.bounding)) return FilterStage::BoundingSphere;
  if (!cap_stage) return FilterStage::Fine;
  const CapCentres c = cap_centres(t, a);
  const double rc = t.rc;
  return reaches(c.upper, rc) && reaches(c.lower, rc) ? FilterStage::Fine : FilterStage::CapSpheres;
}

}  // namespace vibrocoat::dem
