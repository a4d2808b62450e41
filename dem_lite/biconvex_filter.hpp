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

/// Tablet-tablet filter on the centroids and unit axes; with `cap_stage` false only the bounding
/// spheres are checked (the article's baseline, Kodam et al.).
/// The 8 cap-stage checks in closed form: with D = x_b - x_a, the cap balls at x -/+ d axis,
///   bounding A - cap balls of B: |D|^2 + d^2 + 2 d |D . b| <= (r_bound + R_c)^2 (and A for B),
///   cap balls - cap balls: |D|^2 + 2 d^2 + max(2 d |D.a + D.b| + 2 d^2 a.b,
///                                             2 d |D.a - D.b| - 2 d^2 a.b) <= 4 R_c^2,
/// the worst sign of each pair of balls: three dot products instead of eight distances. The
/// limits carry a relative slack of 1e-12, so rounding can only pass a pair, never drop one.
inline FilterStage biconvex_pair_filter(const TabletConstants& t, const Vec3& xa,
                                        const Vec3& axis_a, const Vec3& xb, const Vec3& axis_b,
                                        bool cap_stage = true) {
  const double rb = t.bounding, rc = t.rc, d = t.d;
  const Vec3 dx = xb - xa;
  const double d2 = dot(dx, dx);
  if (d2 > 4.0 * rb * rb) return FilterStage::BoundingSphere;
  if (!cap_stage) return FilterStage::Fine;
  constexpr double slack = 1.0 + 1e-12;
  const double da = dot(dx, axis_a), db = dot(dx, axis_b), ab = dot(axis_a, axis_b);
  const double mixed = (rb + rc) * (rb + rc) * slack - d2 - d * d;
  if (2.0 * d * std::max(std::abs(da), std::abs(db)) > mixed) return FilterStage::CapSpheres;
  const double worst = std::max(2.0 * d * std::abs(da + db) + 2.0 * d * d * ab,
                                2.0 * d * std::abs(da - db) - 2.0 * d * d * ab);
  return d2 + 2.0 * d * d + worst <= 4.0 * rc * rc * slack ? FilterStage::Fine
                                                             : FilterStage::CapSpheres;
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
