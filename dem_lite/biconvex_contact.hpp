/// Fine (exact) contact detection for biconvex tablets (biconvex_geometry.hpp): tablet-tablet,
/// tablet-plane and tablet-cylinder (the inside of the drum wall, which the article's DEM
/// approximated by 96 plates).
///
/// Contract, the same for every feature pair:
///  - `overlap` is the penetration depth: the minimum translation distance that separates the
///    two bodies. A separated pair has overlap <= 0: exactly minus the distance for the plane
///    and the cylinder, and for a tablet pair the gap along the first separating direction
///    found (exactly minus the distance when caps or bands are closest; never below it).
///  - `normal` is the unit direction of that translation, from A toward B (tablet-tablet) or from
///    the tablet toward the wall; moving B by overlap * normal (or A by -overlap * normal)
///    separates them.
///  - `point` is the contact point, midway between the two deepest points (each body's support
///    point along the normal); `point_unique` false where the deepest points form a segment
///    (band on band with parallel axes, band on a plane, band along the cylinder's axis): then
///    `point` is the segment's midpoint.
///  - `feature` names the pair of surface features in contact, `radius_a` / `radius_b` the radii
///    of curvature the Hertz law uses there.
///
/// Method (tablet pair). The tablet is axisymmetric and centrally symmetric, so its support
/// function along a unit n is phi(n . axis) (cap ball R_c - d |c| inside the cap's cone
/// |c| >= cos(alpha), sin(alpha) = r_b / R_c; else the rim, r_b sqrt(1 - c^2) + h_b |c|), and the
/// overlap is min over unit n of f(n) = phi(n . a) + phi(n . b) - n . (x_B - x_A). f is C1 but
/// for kinks on the bands' great circles, so its minimiser is a stationary point of one feature
/// pair, each solved on its own: cap-cap (ball-ball), cap-rim (ball-circle), cap-band
/// (ball-line), band-band (line-line) in closed form; rim-band (a degree-2 trigonometric
/// polynomial) and rim-rim (circle-circle: a 1-D root in the angle on one rim) by bracketed
/// roots on the arcs of the rims that can lie within the overlap of the other tablet. No heap
/// allocation. Measured against a long-double brute-force minimisation of f on random poses
/// with overlaps 1e-8 to 1e-4 m: overlap within 1e-17 m, normal within 1e-9 rad (the oracle's
/// own resolution); cost in bench/bench_contact.cpp.
///
/// Contact point and Hertz radii per feature:
///  - cap: the point of the cap ball along the normal; radius R_c (both principal directions).
///  - band: the band's generator line along the normal, the point taken nearest the other
///    body's deepest point (clamped to the band); radius r_b (around the axis; the band is flat
///    along the axis: the Hertz law uses r_b as the effective radius of this line contact).
///  - rim: the rim point along the normal; the rim is a sharp edge (the cap meets the band at
///    70 deg), whose cross-section the model does not resolve: the radius returned is the rim
///    circle's own radius r_b.
///  - plane: radius infinity; cylinder (concave): radius -R; sphere (sphere_contact.hpp): r.
/// Plane: overlap = phi(up . axis) - up . (x - origin), exact. Cylinder: overlap = max over the
/// tablet of the distance from the axis minus R, a 1-D maximisation over the angle around the
/// axis (caps closed form, rims by Newton); this is the minimum translation distance while the
/// overlap is small against the tablet's curvature relative to the drum's (always so in a DEM).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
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

/// The constants of a tablet's support function and filters, computed once from the geometry
/// (hot loops pass this; a BiconvexGeometry converts to it). Support function along a unit n
/// with c = n . axis: phi(c) = R_c - d |c| on a cap (|c| >= cos(alpha), sin(alpha) = r_b / R_c),
/// else r_b sqrt(1 - c^2) + h_b |c| (rim; the band at c = 0).
struct TabletConstants {
  double rb, hb, rc, d, cos_alpha;
  double rim_min;   // min of phi over the rim region: min(r_b, R_c - d cos(alpha))
  double bounding;  // bounding-sphere radius
  TabletConstants(const BiconvexGeometry& g)  // NOLINT: implicit on purpose
      : rb(g.band_radius()), hb(g.band_half_thickness()), rc(g.cap_radius()),
        d(g.cap_centre_offset()), cos_alpha(std::sqrt(1.0 - (rb / rc) * (rb / rc))),
        rim_min(std::min(rb, rc - d * cos_alpha)), bounding(g.bounding_radius()) {}
  double phi(double c) const {
    const double ac = std::abs(c);
    if (ac >= cos_alpha) return rc - d * ac;
    return rb * std::sqrt(std::max(0.0, 1.0 - c * c)) + hb * ac;
  }
};

/// Tablet A against tablet B (same geometry). The detections take the tablet's constants (a
/// BiconvexGeometry converts; hot loops pass constants computed once).
ContactGeometry biconvex_pair(const TabletConstants& t, const Pose& a, const Pose& b);
/// A persistent contact's certificate, which lets the next steps' checks of the pair skip the
/// search exactly (what the World keeps per listed pair; not part of the checkpoint: an empty
/// one only costs a full check). Its branch m, the winner of the certifying full check, is
///  - cap on cap: the caps facing sa a and sb b, where f is 2 R_c - n . (c_B - c_A) (c the cap
///    balls' centres), whose one stationary point is the direction c_B - c_A;
///  - cap on rim: the cap sa of the ball's tablet (A's when `toward` is +1, else B's) against
///    the rim sb of the other's circle (centre m, axis u), where, with o = toward n the ball's
///    tablet's outward direction, f is F(o) = R_c + r_b |o perp u| - o . (m - c) = R_c - min
///    over the circle's points q of o . (q - c): minus a concave function, whose one local
///    minimum on the sphere is o toward the circle's point nearest the ball's centre c.
/// With f the pair's f(n) at the certifying full check:
///  - `floor` <= f at every stationary point of f but m's (every other candidate of the full
///    enumeration, the rims searched whole, pruned at overlap + 1 mm);
///  - since then f has moved by at most change = |delta' - delta| + r_bound (|a' - a| + |b' - b|)
///    at every n (a rotation moves each point of a tablet by at most r_bound |a' - a|);
///  - on the boundary of m's region, f >= `edge`, closed form: cap-cap, the least of the
///    branch's linear f on the two caps' cones; cap-rim, the least of F on the rim's two region
///    circles (o . u fixed, F linear in o) and of R_c - o . (q - c) (q the nearest point, F >=
///    that) on the cap's cone.
/// So outside the region f' >= min(edge - 2 change, floor - change); if m's point (its region's
/// only local minimum) lies inside the region with f' below that, it is the global minimum, the
/// result the full check would return, bit for bit (computed by the same arithmetic).
struct ContactReuse {
  enum class Branch : std::uint8_t { None, CapCap, CapRim };
  Vec3 normal, delta, a, b;  // at the certifying check: its normal, x_B - x_A, unit axes
  double floor = 0;
  Branch branch = Branch::None;  // None: no certificate
  signed char sa = 0, sb = 0;    // cap-cap: the caps; cap-rim: the ball's cap, the circle's rim
                                 // (+1: the feature on +axis)
  signed char toward = 0;        // cap-rim: +1 the ball is A's, -1 B's
  std::uint8_t used = 0;               // the certificate served a step
  std::uint8_t wait = 0, misses = 0;  // full checks before the next certificate attempt (back-off)
};
/// biconvex_pair, reusing `reuse` where it proves its branch still wins (`reused` true: no
/// search), else the full check, which renews the certificate when a cap-cap branch or a
/// cap-rim nearest point wins.
ContactGeometry biconvex_pair_reusing(const TabletConstants& t, const Pose& a, const Pose& b,
                                      ContactReuse& reuse, bool& reused);
/// Separating-axis test along the unit direction n (from A toward B): true when the tablets'
/// extents along n do not overlap, f(n) = phi(n . a) + phi(n . b) - n . (x_B - x_A) <= 0 (phi
/// the support function). The overlap biconvex_pair returns is min over n of f, so this is true
/// only for a pair that is separated (or just touching, overlap 0): an exact certificate that
/// needs no search, for the World to try the last step's normal and the centre line before the
/// fine detection (most pairs the filters pass are not in contact). The first form takes the
/// centroids and unit axes (the World keeps each tablet's axis per step).
inline bool biconvex_separated_along(const TabletConstants& t, const Vec3& xa, const Vec3& axis_a,
                                     const Vec3& xb, const Vec3& axis_b, const Vec3& n) {
  return t.phi(dot(n, axis_a)) + t.phi(dot(n, axis_b)) <= dot(n, xb - xa);
}
inline bool biconvex_separated_along(const TabletConstants& t, const Pose& a, const Pose& b,
                                     const Vec3& n) {
  return biconvex_separated_along(t, a.x, body_z(a.q), b.x, body_z(b.q), n);
}
/// Tablet against the plane through `origin` with unit `up` normal, the solid on the -up side.
ContactGeometry biconvex_plane(const TabletConstants& t, const Pose& a, const Vec3& origin,
                               const Vec3& up);
/// Tablet inside the cylinder of radius `radius` about the axis through `centre` along unit
/// `axis` (the solid outside); the normal points outward, from the tablet toward the wall.
ContactGeometry biconvex_cylinder(const TabletConstants& t, const Pose& a, const Vec3& centre,
                                  const Vec3& axis, double radius);

}  // namespace vibrocoat::dem
