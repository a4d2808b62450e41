// Fine contact detection for biconvex tablets. The tablet is axisymmetric and centrally
// symmetric, so its support function in a unit direction n depends only on c = n . axis:
//   phi(c) = R_c - d |c|                         (cap: |c| >= cos(alpha), sin(alpha) = r_b / R_c)
//   phi(c) = r_b sqrt(1 - c^2) + h_b |c|         (rim; at c = 0 the whole band supports)
// and for two tablets the penetration depth is min over unit n of
//   f(n) = phi(n . a) + phi(n . b) - n . (x_B - x_A)
// (minus the distance when separated). f is C1 except on the great circles n . a = 0 and
// n . b = 0 (the bands), so its minimiser is a stationary point of one feature pair's formula:
// cap-cap (two balls), cap-rim (ball and circle), cap-band (ball and line), band-band (two
// lines) in closed form; rim-band (circle and line: a degree-2 trigonometric polynomial) and
// rim-rim (two circles: a 1-D root in the angle on one circle) by bracketed roots. f evaluated
// at any direction is an upper bound of the depth, so the minimum over a superset of the
// stationary points is exact; the rim searches run only where a bound says they can win.
#include "dem_lite/biconvex_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace vibrocoat::dem {

std::string feature_name(Feature f) {
  switch (f) {
    case Feature::Cap: return "cap";
    case Feature::Band: return "band";
    case Feature::Rim: return "rim";
    case Feature::Plane: return "plane";
    case Feature::Cylinder: return "cylinder";
    case Feature::Sphere: return "sphere";
  }
  return "unknown";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A direction within this of a band's great circle (|n . axis|) counts as band-supported, and
// region tests accept candidates this far outside their region (they are upper bounds anyway).
constexpr double kBandCos = 1e-12;
constexpr double kSlack = 1e-9;

using Shape = TabletConstants;

Vec3 unit(const Vec3& v) { return (1.0 / norm(v)) * v; }
double sgn(double v) { return v < 0 ? -1.0 : 1.0; }
Vec3 perp_to(const Vec3& v, const Vec3& axis) { return v - dot(v, axis) * axis; }
/// A unit vector perpendicular to unit `a`.
Vec3 any_perp(const Vec3& a) {
  const Vec3 t = std::abs(a.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return unit(perp_to(t, a));
}

/// The tablet's feature supporting unit direction n (c = n . axis).
Feature feature_at(const Shape& s, double c) {
  const double ac = std::abs(c);
  if (ac >= s.cos_alpha) return Feature::Cap;
  return ac <= kBandCos ? Feature::Band : Feature::Rim;
}
double radius_of(const Shape& s, Feature f) { return f == Feature::Cap ? s.rc : s.rb; }

/// Support point (relative to the centroid) of the tablet with axis a in unit direction n; on
/// the band the point of the band's centre line (z = 0) is returned.
Vec3 support_point(const Shape& s, const Vec3& a, const Vec3& n) {
  const double c = dot(n, a);
  const Feature f = feature_at(s, c);
  if (f == Feature::Cap) return s.rc * n - (s.d * sgn(c)) * a;
  const Vec3 radial = unit(perp_to(n, a));
  if (f == Feature::Band) return s.rb * radial;
  return s.rb * radial + (s.hb * sgn(c)) * a;
}

struct PairProblem {
  const Shape& s;
  Vec3 xa, xb, a, b, delta;
  double best = kInf;
  Vec3 best_n{0, 0, 1};
  double f(const Vec3& n) const { return s.phi(dot(n, a)) + s.phi(dot(n, b)) - dot(n, delta); }
  void consider(const Vec3& n_raw) {
    const double len = norm(n_raw);
    if (!(len > 1e-300)) return;
    const Vec3 n = (1.0 / len) * n_raw;
    const double v = f(n);
    if (v < best) { best = v; best_n = n; }
  }
  /// Region tests of a candidate's features, c = n . a for A and -n . b for B. A candidate
  /// outside its feature pair's region is not a stationary point of f and is skipped (the
  /// region's boundary points are candidates of the neighbouring pair too: f is C1 there).
  bool cap_ok(double c, double sign) const { return sign * c >= s.cos_alpha - kSlack; }
  bool rim_ok(double c, double sign) const {
    const double v = sign * c;
    return v >= -kSlack && v <= s.cos_alpha + kSlack;
  }
};

/// Ball (centre c_a, the cap of A facing sa a) against ball c_b (the cap of B facing sb b): the
/// branch's one stationary point, the direction c_b - c_a, when it lies in both caps' regions.
void cap_cap_branch(PairProblem& p, double sa, double sb) {
  const Vec3 ca = p.xa - (p.s.d * sa) * p.a, cb = p.xb - (p.s.d * sb) * p.b;
  const Vec3 n = cb - ca;
  const double len = norm(n);
  if (p.cap_ok(dot(n, p.a) / len, sa) && p.cap_ok(-dot(n, p.b) / len, sb)) p.consider(n);
}
/// Every cap-cap branch but (skip_a, skip_b) (0: none skipped).
void cap_cap(PairProblem& p, double skip_a = 0, double skip_b = 0) {
  for (double sa : {1.0, -1.0})
    for (double sb : {1.0, -1.0})
      if (sa != skip_a || sb != skip_b) cap_cap_branch(p, sa, sb);
}

/// Can a direction n with n . dir_hat >= cos_beta have sign(n . v) = +1 (v unit)? Used to skip
/// rim searches that cannot beat the best candidate.
bool cone_meets_half_space(const Vec3& dir_hat, double cos_beta, const Vec3& v) {
  if (cos_beta <= -1.0) return true;
  if (cos_beta > 1.0) return false;
  // gamma = angle(dir_hat, v); the cone reaches v's half-space iff gamma - beta <= pi / 2.
  const double cg = std::clamp(dot(dir_hat, v), -1.0, 1.0);
  if (cg >= cos_beta) return true;  // gamma <= beta
  const double sg = std::sqrt(1.0 - cg * cg), sb = std::sqrt(1.0 - cos_beta * cos_beta);
  return cg * cos_beta + sg * sb >= -kSlack;  // cos(gamma - beta) >= 0
}

/// Can a direction n with n . dir_hat >= cos_beta lie within the cone n . v >= cos_alpha
/// (v unit)? The cones meet iff angle(dir_hat, v) <= beta + alpha.
bool cone_meets_cone(const Vec3& dir_hat, double cos_beta, const Vec3& v, double cos_alpha) {
  if (cos_beta <= -1.0) return true;
  if (cos_beta > 1.0) return false;
  const double cg = dot(dir_hat, v);
  if (cg >= cos_beta) return true;
  const double sb = std::sqrt(1.0 - cos_beta * cos_beta), sa = std::sqrt(1.0 - cos_alpha * cos_alpha);
  const double c_sum = cos_beta * cos_alpha - sb * sa;  // cos(beta + alpha)
  const bool sum_past_pi = cos_beta <= -cos_alpha;  // beta >= pi - alpha
  return sum_past_pi || cg >= c_sum - kSlack;
}

/// One cap-rim candidate, or (0 fields) any: the ball's cap sc, the circle's rim sr, the circle
/// point (side +1: nearest the ball's centre, -1: farthest) and n's sign along it (sgn +1: from
/// the ball's centre toward the point).
struct CapRimPick {
  double sc = 0, sr = 0, side = 0, sgn = 0;
  bool is(double c, double r, double sd, double sg) const {
    return sc == c && sr == r && side == sd && sgn == sg;
  }
};

/// Ball of one tablet (centre c) against the rim circles of the other (centre x, axis ax):
/// the stationary directions join c to the nearest and farthest points of each circle. `toward`
/// is +1 when the ball belongs to A (n from ball to circle), -1 when it belongs to B. Only the
/// candidate `only` when it is set (by the same arithmetic), never `except`.
void cap_rim(PairProblem& p, const Vec3& xball, const Vec3& aball, const Vec3& xcirc,
             const Vec3& acirc, double toward, const CapRimPick& only = {},
             const CapRimPick& except = {}) {
  // f < best needs n . delta > phi_cap_min + rim_min - best (phi >= R_c - d on a cap): n in a
  // cone about delta that must reach the cap's cone and the rim's half-space.
  const double dist = norm(p.delta);
  const Vec3 dh = dist > 0 ? (1.0 / dist) * p.delta : Vec3{0, 0, 1};
  const double cos_beta = dist > 0 ? (p.s.rc - p.s.d + p.s.rim_min - p.best) / dist - kSlack : -2.0;
  const bool picked = only.sc != 0;
  for (double sc : {1.0, -1.0}) {
    if (picked && sc != only.sc) continue;
    const Vec3 c = xball - (p.s.d * sc) * aball;
    if (!cone_meets_cone(dh, cos_beta, (toward * sc) * aball, p.s.cos_alpha)) continue;
    for (double sr : {1.0, -1.0}) {
      if (picked && sr != only.sr) continue;
      if (!cone_meets_half_space(dh, cos_beta, (-toward * sr) * acirc)) continue;
      const Vec3 m = xcirc + (p.s.hb * sr) * acirc;
      const Vec3 w = perp_to(c - m, acirc);
      const double lw = norm(w);
      const Vec3 e = lw > 1e-300 ? (1.0 / lw) * w : any_perp(acirc);
      for (double side : {1.0, -1.0}) {
        if (picked && side != only.side) continue;
        const Vec3 q = m + (side * p.s.rb) * e;
        const Vec3 dq = q - c;
        const double len = norm(dq);
        if (!(len > 1e-300)) continue;
        // n = +/- toward dq / len; the ball's tablet sees +/- dq / len along its own outward
        // direction (toward n for A, -n for B), so one sign can fit the cap region.
        const double cb = dot(dq, aball) / len, cc = dot(dq, acirc) / len;
        for (double sgn_n : {1.0, -1.0}) {
          if ((picked && sgn_n != only.sgn) || except.is(sc, sr, side, sgn_n)) continue;
          if (p.cap_ok(sgn_n * cb, sc) && p.rim_ok(-sgn_n * cc, sr)) p.consider((toward * sgn_n) * dq);
        }
      }
    }
  }
}

/// The band of one tablet (axis through xband along aband) against the balls of the other: the
/// direction from the axis to the ball's centre. `toward` as in cap_rim (+1: band of A).
void band_cap(PairProblem& p, const Vec3& xband, const Vec3& aband, const Vec3& xball,
              const Vec3& aball, double toward) {
  for (double sc : {1.0, -1.0}) {
    const Vec3 c = xball - (p.s.d * sc) * aball;
    const Vec3 n = perp_to(c - xband, aband);  // the ball's tablet sees -n along its outward side
    const double len = norm(n);
    if (len > 1e-300 && p.cap_ok(-dot(n, aball) / len, sc)) p.consider(toward * n);
  }
}

/// Band against band: the common perpendicular of the axes, or (parallel axes) the offset.
void band_band(PairProblem& p) {
  const Vec3 ab = cross(p.a, p.b);
  p.consider(dot(ab, p.delta) >= 0 ? ab : -ab);
  p.consider(perp_to(p.delta, p.a));
  p.consider(perp_to(p.delta, p.b));
}

/// Root of g on [t0, t1] with g(t0) g(t1) < 0 (Illinois regula falsi); the iterate with the
/// smallest |g|.
template <class G>
double bracketed_root(const G& g, double t0, double g0, double t1, double g1) {
  int side = 0;
  double best_t = std::abs(g0) < std::abs(g1) ? t0 : t1, best_g = std::min(std::abs(g0), std::abs(g1));
  for (int it = 0; it < 60 && std::abs(t1 - t0) > 1e-15; ++it) {
    const double t = (t0 * g1 - t1 * g0) / (g1 - g0);
    const double gt = g(t);
    if (std::abs(gt) < best_g) { best_g = std::abs(gt); best_t = t; }
    if (gt == 0) return t;
    if ((gt < 0) == (g1 < 0)) {
      t1 = t; g1 = gt;
      if (side == -1) g0 *= 0.5;
      side = -1;
    } else {
      t0 = t; g0 = gt;
      if (side == +1) g1 *= 0.5;
      side = +1;
    }
  }
  return best_t;
}

/// Sign changes of g on n equal steps over [lo, hi], each refined to a root handed to `root`.
template <class G, class R>
void interval_roots(const G& g, double lo, double hi, int n, const R& root) {
  const double h = (hi - lo) / n;
  double t0 = lo, g0 = g(lo);
  for (int i = 1; i <= n; ++i) {
    const double t1 = i == n ? hi : lo + i * h, g1 = g(t1);
    if (g0 == 0) root(t0);
    else if ((g0 < 0) != (g1 < 0)) root(bracketed_root(g, t0, g0, t1, g1));
    t0 = t1; g0 = g1;
  }
  if (g0 == 0) root(t0);
}

/// An arc t in [mid - half, mid + half] of the circle m + r_b (cos t e1 + sin t e2).
struct Arc {
  double mid = 0, half = std::numbers::pi;
};
/// The arc of the circle within distance r of the point c, before its trigonometry: empty, the
/// whole circle, or the part where cos(t - t_p) <= kappa (t_p from the circle centre's offset
/// p1, p2 from c): half-width pi - acos(kappa) about t_p + pi.
struct ArcBound {
  enum Kind { Empty, Partial, Whole } kind = Whole;
  double kappa = 0, p1 = 0, p2 = 0;
  double half() const {
    return kind == Whole ? std::numbers::pi : kind == Empty ? -1.0 : std::numbers::pi - std::acos(kappa);
  }
  Arc arc() const {
    if (kind == Partial) return {std::atan2(p2, p1) + std::numbers::pi, half()};
    return {0.0, half()};
  }
};
ArcBound arc_near(const Vec3& m, const Vec3& e1, const Vec3& e2, double rb, const Vec3& c, double r) {
  const Vec3 mc = m - c;
  ArcBound a;
  a.p1 = dot(e1, mc);
  a.p2 = dot(e2, mc);
  const double rho = std::sqrt(a.p1 * a.p1 + a.p2 * a.p2);
  // |m - c + r_b u|^2 <= r^2  <=>  rho cos(t - t_p) <= kappa rho.
  const double num = r * r - dot(mc, mc) - rb * rb;
  if (rho < 1e-300) {
    a.kind = num >= 0 ? ArcBound::Whole : ArcBound::Empty;
    return a;
  }
  a.kappa = num / (2.0 * rb * rho);
  a.kind = a.kappa >= 1.0 ? ArcBound::Whole : a.kappa < -1.0 ? ArcBound::Empty : ArcBound::Partial;
  return a;
}
/// Is arc c narrower than arc b (c.half() < b.half()), both non-empty, deciding without the
/// acos where it can: a partial arc is narrower than the whole circle (acos(kappa) > 1e-8 for
/// kappa < 1); the half-width pi - acos(kappa) increases with kappa, by at least the kappa
/// difference (|acos'| >= 1), so kappas 1e-14 apart order the computed half-widths (each within
/// ~1e-15 of exact); closer ones are decided on the half-widths themselves.
bool narrower(const ArcBound& c, const ArcBound& b) {
  if (c.kind == ArcBound::Whole) return false;
  if (b.kind == ArcBound::Whole) return true;
  if (c.kappa < b.kappa - 1e-14) return true;
  if (c.kappa > b.kappa + 1e-14) return false;
  return c.half() < b.half();
}
/// The narrowest of the arcs of the circle within `margin` of the other tablet's three spheres
/// (bounding sphere and cap balls): the tablet lies in each, so a point of the circle within
/// `margin` of it lies in all three arcs. An empty arc ends the search (no point is in all).
Arc arc_near_tablet(const Shape& s, const Vec3& m, const Vec3& e1, const Vec3& e2,
                    const Vec3& x_other, const Vec3& a_other, double r_bound, double margin) {
  ArcBound best = arc_near(m, e1, e2, s.rb, x_other, r_bound + margin);
  if (best.kind == ArcBound::Empty) return {0.0, -1.0};
  for (double sc : {1.0, -1.0}) {
    const ArcBound c = arc_near(m, e1, e2, s.rb, x_other - (s.d * sc) * a_other, s.rc + margin);
    if (c.kind == ArcBound::Empty) return {0.0, -1.0};
    if (narrower(c, best)) best = c;
  }
  return best.arc();
}
int samples_for(const Arc& arc, int full) {
  return std::max(2, static_cast<int>(std::ceil(full * arc.half / std::numbers::pi)));
}

/// The band of one tablet (axis line xband + z aband) against the rim circles of the other
/// (centre m, axis acirc): critical points of the line-circle distance, where the circle's
/// tangent is normal to the line's radial direction. With e1 along the circle-plane projection
/// of aband (component s), the condition is the trigonometric polynomial
///   g(t) = -p1 sin t + p2 cos t + (r_b s^2 / 2) sin 2t = 0,
/// searched on the arc of the circle within `margin` of the band's tablet.
void band_rim(PairProblem& p, const Vec3& xband, const Vec3& aband, const Vec3& xcirc,
              const Vec3& acirc, double toward, double r_bound, double margin) {
  const Vec3 pa = perp_to(aband, acirc);
  const double s = norm(pa);
  const Vec3 e1 = s > 1e-12 ? (1.0 / s) * pa : any_perp(acirc);
  const Vec3 e2 = cross(acirc, e1);
  const double a1 = dot(e1, aband);  // = s, or ~0 in the parallel case
  for (double sr : {1.0, -1.0}) {
    const Vec3 m = xcirc + (p.s.hb * sr) * acirc;
    const double mg = margin == kInf ? kInf : std::min(margin, p.best + kSlack);
    const Arc arc = arc_near_tablet(p.s, m, e1, e2, xband, aband, r_bound, mg);
    if (arc.half < 0) continue;
    const Vec3 pm = perp_to(m - xband, aband);
    const double p1 = dot(e1, pm), p2 = dot(e2, pm), k = p.s.rb * a1 * a1;
    const auto g = [&](double t) {
      const double st = std::sin(t), ct = std::cos(t);
      return -p1 * st + p2 * ct + k * st * ct;
    };
    interval_roots(g, arc.mid - arc.half, arc.mid + arc.half, samples_for(arc, 12), [&](double t) {
      const Vec3 q = m + p.s.rb * (std::cos(t) * e1 + std::sin(t) * e2);
      p.consider(toward * perp_to(q - xband, aband));
    });
  }
}

/// Rim circle of A against rim circle of B: for the point q_A(t) of A's circle, the nearest
/// (and farthest) point q_B of B's circle is closed form; a critical point of the circle-circle
/// distance has (q_A - q_B) normal to A's tangent at t. Searched on `arc` of A's circle (basis
/// e1, e2); the farthest branch only when `far` (it gives |f| >= r_b).
void rim_rim(PairProblem& p, double ta, double tb, const Vec3& e1, const Vec3& e2, const Arc& arc,
             bool far) {
  const Shape& s = p.s;
  const Vec3 ma = p.xa + (s.hb * ta) * p.a, mb = p.xb + (s.hb * tb) * p.b;
  for (double branch : {1.0, -1.0}) {
    if (branch < 0 && !far) break;
    const auto points = [&](double t, Vec3& qa, Vec3& qb, Vec3& ua, Vec3& tan) {
      const double c = std::cos(t), sn = std::sin(t);
      ua = c * e1 + sn * e2;
      tan = c * e2 - sn * e1;
      qa = ma + s.rb * ua;
      const Vec3 w = perp_to(qa - mb, p.b);
      const double lw = norm(w);
      const Vec3 eb = lw > 1e-300 ? (1.0 / lw) * w : any_perp(p.b);
      qb = mb + (branch * s.rb) * eb;
    };
    const auto g = [&](double t) {
      Vec3 qa, qb, ua, tan;
      points(t, qa, qb, ua, tan);
      return dot(qa - qb, tan);
    };
    interval_roots(g, arc.mid - arc.half, arc.mid + arc.half, samples_for(arc, 16), [&](double t) {
      Vec3 qa, qb, ua, tan;
      points(t, qa, qb, ua, tan);
      const Vec3 dq = qa - qb;
      // A's rim supports n only where n points outward from A's circle.
      p.consider(dot(dq, ua) >= 0 ? dq : -dq);
    });
  }
}

/// Contact point and features at the minimising direction n of a tablet pair.
ContactGeometry finish_pair(const PairProblem& p) {
  const Shape& s = p.s;
  const Vec3 n = p.best_n;
  ContactGeometry cg;
  cg.overlap = p.best;
  cg.normal = n;
  const double ca = dot(n, p.a), cb = dot(n, p.b);
  cg.feature_a = feature_at(s, ca);
  cg.feature_b = feature_at(s, cb);
  cg.radius_a = radius_of(s, cg.feature_a);
  cg.radius_b = radius_of(s, cg.feature_b);
  Vec3 pa = p.xa + support_point(s, p.a, n), pb = p.xb + support_point(s, p.b, -n);
  const bool band_a = cg.feature_a == Feature::Band, band_b = cg.feature_b == Feature::Band;
  const auto slide = [&](const Vec3& on_line, const Vec3& axis, const Vec3& target) {
    const double z = std::clamp(dot(target - on_line, axis), -s.hb, s.hb);
    return on_line + z * axis;
  };
  if (band_a && band_b) {
    const Vec3 ab = cross(p.a, p.b);
    const double sin2 = dot(ab, ab);
    if (sin2 > 1e-18) {  // crossed bands: closest points of the two contact lines
      const Vec3 r = pb - pa;
      const double ab_dot = dot(p.a, p.b);
      const double za = (dot(r, p.a) - ab_dot * dot(r, p.b)) / sin2;
      const double zb = (ab_dot * dot(r, p.a) - dot(r, p.b)) / sin2;
      pa = pa + std::clamp(za, -s.hb, s.hb) * p.a;
      pb = pb + std::clamp(zb, -s.hb, s.hb) * p.b;
    } else {  // parallel bands touch along a segment: its midpoint
      const double off = dot(pb - pa, p.a);
      const double lo = std::max(-s.hb, off - s.hb), hi = std::min(s.hb, off + s.hb);
      const double zm = 0.5 * (lo + hi);
      pa = pa + zm * p.a;
      pb = pb + (zm - off) * p.a;
      cg.point_unique = false;
    }
  } else if (band_a) {
    pa = slide(pa, p.a, pb);
  } else if (band_b) {
    pb = slide(pb, p.b, pa);
  }
  cg.point = 0.5 * (pa + pb);
  return cg;
}

/// Is point x in the tablet at centroid c with axis a (cylinder and both cap balls)?
bool inside(const Shape& s, const Vec3& c, const Vec3& a, const Vec3& x) {
  const Vec3 r = x - c;
  const double z = dot(r, a), rho2 = dot(r, r) - z * z;
  return rho2 <= s.rb * s.rb && rho2 + (z + s.d) * (z + s.d) <= s.rc * s.rc &&
         rho2 + (z - s.d) * (z - s.d) <= s.rc * s.rc;
}

/// Least f over the directions n normal to one tablet's axis whose support on the other tablet
/// is its rim or band: there |n . b| <= min(s_ab, cos(alpha)) with s_ab = |a x b|, and phi,
/// concave on [0, 1], is least at an end of that interval; the band gives r_b, and
/// |n . delta| <= |delta| perpendicular to the axis is subtracted by the caller.
double band_rim_floor(const Shape& s, double s_ab) {
  return s.rb + std::min(s.rb, s.phi(std::min(s_ab, s.cos_alpha)));
}
/// A lower bound of the distance between rim ta of A and rim tb of B (circles about m_A, m_B):
/// every point of B's circle lies at least |a . (m_B - m_A)| - r_b s_ab from the plane of A's
/// circle, and the other way round. A penetrating pair's rim-rim stationary point has f equal
/// to the distance of its two circle points, so f is at least this.
double rims_apart(const PairProblem& p, double ta, double tb, double s_ab) {
  const Shape& s = p.s;
  const Vec3 dm = (p.xb + (s.hb * tb) * p.b) - (p.xa + (s.hb * ta) * p.a);
  return std::max(std::abs(dot(p.a, dm)), std::abs(dot(p.b, dm))) - s.rb * s_ab;
}

/// The rim-band and rim-rim searches. A rim-supported direction has phi >= rim_min on that
/// tablet and phi >= r_b on a band, so f(n) < best needs n . delta above a bound: skip where no
/// such n exists. The rims' arcs within `margin` of the other tablet are searched.
void rim_searches(PairProblem& p, double rbound, double margin) {
  const Shape& s = p.s;
  // In the restricted (penetrating) search the margins shrink as the best overlap does; the
  // unrestricted one (margin infinite) looks for a separation, whose witness may lie farther.
  const auto cur_margin = [&] { return margin == kInf ? kInf : std::min(margin, p.best + kSlack); };
  const double s_ab = norm(cross(p.a, p.b));
  const double band_rim_least = band_rim_floor(s, s_ab);
  const auto band_rim_need = [&] { return band_rim_least - p.best - kSlack; };
  if (norm(perp_to(p.delta, p.a)) > band_rim_need()) band_rim(p, p.xa, p.a, p.xb, p.b, +1.0, rbound, cur_margin());
  if (norm(perp_to(p.delta, p.b)) > band_rim_need()) band_rim(p, p.xb, p.b, p.xa, p.a, -1.0, rbound, cur_margin());
  const double dist = norm(p.delta);
  // Coincident centroids: no cone bound (cos_beta = -2 below).
  const Vec3 dh = dist > 0 ? (1.0 / dist) * p.delta : Vec3{0, 0, 1};
  // The facing rims first: their result shrinks the others' arcs.
  const double ta0 = sgn(dot(p.a, p.delta)), tb0 = -sgn(dot(p.b, p.delta));
  const Vec3 e1 = any_perp(p.a), e2 = cross(p.a, e1);
  for (double ta : {ta0, -ta0}) {
    // The arc of A's rim ta near B (reused for both rims of B: a wider arc is still valid).
    const Arc arc = arc_near_tablet(s, p.xa + (s.hb * ta) * p.a, e1, e2, p.xb, p.b, rbound, cur_margin());
    if (arc.half < 0) continue;
    for (double tb : {tb0, -tb0}) {
      const double cos_beta = dist > 0 ? (2.0 * s.rim_min - p.best) / dist - kSlack : -2.0;
      // The farthest-point branch gives |f| >= r_b: it can win only an overlap >= r_b (a
      // separated pair's closest points are nearest points).
      const bool far = p.best >= s.rb;
      // Penetrating (the restricted search), the rims' candidates lie at least their circles'
      // distance apart, which rims_apart bounds from below.
      if (margin != kInf && rims_apart(p, ta, tb, s_ab) >= p.best + kSlack) continue;
      // A's rim ta supports n with ta n.a > 0; B's rim tb supports -n with tb n.b < 0.
      if (cone_meets_half_space(dh, cos_beta, ta * p.a) && cone_meets_half_space(dh, cos_beta, -tb * p.b))
        rim_rim(p, ta, tb, e1, e2, arc, far);
    }
  }
}

PairProblem pair_problem(const Shape& s, const Pose& a, const Pose& b) {
  PairProblem p{s, a.x, b.x, body_z(a.q), body_z(b.q), b.x - a.x};
  p.a = unit(p.a);
  p.b = unit(p.b);
  return p;
}

// The certificate's search reaches this far above the overlap (m): a reuse lasts until the
// bodies' motion since the certifying check (the Lipschitz bound `change` below) eats the gap.
constexpr double kReuseCeiling = 1e-3;
// Rounding allowance of the reuse's comparisons (m; f is computed to ~1e-18 m).
constexpr double kReuseRound = 1e-14;

/// max of n . D over the unit n with n . u = c0 (u unit, s0 = sqrt(1 - c0^2)).
double circle_max(const Vec3& D, const Vec3& u, double c0, double s0) {
  const double du = dot(D, u);
  return c0 * du + s0 * norm(D - du * u);
}

/// The least f on the boundary of cap-cap branch (sa, sb)'s region (the two caps' cones), where
/// f is the branch's 2 R_c - n . (c_B - c_A).
double cap_cap_edge(const PairProblem& p, double sa, double sb) {
  const Shape& s = p.s;
  const Vec3 D = (p.xb - (s.d * sb) * p.b) - (p.xa - (s.d * sa) * p.a);
  const double sin_alpha = s.rb / s.rc;
  return 2.0 * s.rc - std::max(circle_max(D, sa * p.a, s.cos_alpha, sin_alpha),
                               circle_max(D, -sb * p.b, s.cos_alpha, sin_alpha));
}

/// A lower bound of f on the boundary of the region of cap-rim branch (sc, sr): the cap sc of
/// the ball's tablet (A's when `toward` is +1) against the rim sr of the other (circle centre m,
/// axis u). With o = toward n, f there is F(o) = R_c + r_b |o perp u| - o . (m - c): on the
/// rim's two region circles (o . u fixed: the band's and the cap's edge) F is linear in o, so
/// its least value is closed form; on the cap's cone F = R_c - min over the circle's points q
/// of o . (q - c) >= R_c - o . (q - c) at the circle's point q nearest c.
double cap_rim_edge(const PairProblem& p, double toward, double sc, double sr) {
  const Shape& s = p.s;
  const bool ball_a = toward > 0;
  const Vec3 &xball = ball_a ? p.xa : p.xb, &aball = ball_a ? p.a : p.b;
  const Vec3 &xcirc = ball_a ? p.xb : p.xa, &acirc = ball_a ? p.b : p.a;
  const Vec3 c = xball - (s.d * sc) * aball, m = xcirc + (s.hb * sr) * acirc;
  const Vec3 w = perp_to(c - m, acirc);
  const double lw = norm(w);
  const Vec3 q = m + s.rb * (lw > 1e-300 ? (1.0 / lw) * w : any_perp(acirc));
  const Vec3 u = -sr * acirc;  // the rim's region: 0 <= o . u <= cos(alpha)
  const double sin_alpha = s.rb / s.rc;
  return std::min({s.rc + s.rb - circle_max(m - c, u, 0.0, 1.0),
                   s.rc + s.rb * sin_alpha - circle_max(m - c, u, s.cos_alpha, sin_alpha),
                   s.rc - circle_max(q - c, sc * aball, s.cos_alpha, sin_alpha)});
}

/// Do value bounds leave every stationary point of a penetrating pair's rim-band and rim-rim
/// families at or above `level` (no search)? Band of A against a rim of B: f >=
/// band_rim_floor - |delta perpendicular to a| (B's band alike); rim against rim: rims_apart or
/// rim_searches' cone bound.
bool rim_families_above(const PairProblem& p, double level) {
  const Shape& s = p.s;
  const double s_ab = norm(cross(p.a, p.b));
  const double band_rim_need = band_rim_floor(s, s_ab) - level - kSlack;
  if (norm(perp_to(p.delta, p.a)) > band_rim_need || norm(perp_to(p.delta, p.b)) > band_rim_need)
    return false;
  const double dist = norm(p.delta);
  if (!(dist > 0)) return false;
  const Vec3 dh = (1.0 / dist) * p.delta;
  const double cos_beta = (2.0 * s.rim_min - level) / dist - kSlack;
  for (double ta : {1.0, -1.0})
    for (double tb : {1.0, -1.0}) {
      if (rims_apart(p, ta, tb, s_ab) >= level + kSlack) continue;
      if (cone_meets_half_space(dh, cos_beta, ta * p.a) && cone_meets_half_space(dh, cos_beta, -tb * p.b))
        return false;
    }
  return true;
}

/// A lower bound of f at every stationary point of f but the one of the branch m (`overlap` its
/// value), at most `ceiling`: the least closed-form candidate of every other
/// branch and feature pair, and the highest of the levels ceiling, overlap + (ceiling -
/// overlap) / 4, / 16 that the rim families' value bounds clear (no search). `overlap` when
/// none does (no certificate).
double other_stationary_floor(const PairProblem& base, const ContactReuse& m, double overlap,
                              double ceiling) {
  PairProblem p{base.s, base.xa, base.xb, base.a, base.b, base.delta};
  double level = ceiling;
  while (!rim_families_above(p, level)) {
    level = overlap + 0.25 * (level - overlap);
    if (level <= overlap + 0.05 * (ceiling - overlap)) return overlap;
  }
  p.best = level;
  const bool cap_cap_won = m.branch == ContactReuse::Branch::CapCap;
  cap_cap(p, cap_cap_won ? m.sa : 0, cap_cap_won ? m.sb : 0);
  const bool cap_rim_won = m.branch == ContactReuse::Branch::CapRim;
  const CapRimPick won{double(m.sa), double(m.sb), 1.0, 1.0};
  cap_rim(p, p.xa, p.a, p.xb, p.b, +1.0, {}, cap_rim_won && m.toward > 0 ? won : CapRimPick{});
  cap_rim(p, p.xb, p.b, p.xa, p.a, -1.0, {}, cap_rim_won && m.toward < 0 ? won : CapRimPick{});
  band_cap(p, p.xa, p.a, p.xb, p.b, +1.0);
  band_cap(p, p.xb, p.b, p.xa, p.a, -1.0);
  band_band(p);
  return p.best;
}

}  // namespace

ContactGeometry biconvex_pair(const TabletConstants& s, const Pose& a, const Pose& b) {
  PairProblem p = pair_problem(s, a, b);
  cap_cap(p);
  cap_rim(p, p.xa, p.a, p.xb, p.b, +1.0);
  cap_rim(p, p.xb, p.b, p.xa, p.a, -1.0);
  band_cap(p, p.xa, p.a, p.xb, p.b, +1.0);
  band_cap(p, p.xb, p.b, p.xa, p.a, -1.0);
  band_band(p);
  // Separated: a closed-form direction already separates (overlap <= 0: the gap along it).
  if (p.best <= 0) return finish_pair(p);
  // Penetrating, the deepest point of a rim lies within the overlap (< best) of the other
  // tablet: search only those arcs of the rims, then certify the penetration by the contact
  // point lying in both tablets. Without the certificate (a separation only a rim search can
  // see, or a marginal case) search the whole rims.
  rim_searches(p, s.bounding, p.best + kSlack);
  ContactGeometry cg = finish_pair(p);
  if (cg.overlap > 0 && !(inside(s, p.xa, p.a, cg.point) && inside(s, p.xb, p.b, cg.point))) {
    rim_searches(p, s.bounding, kInf);
    cg = finish_pair(p);
  }
  return cg;
}

namespace {
using Branch = ContactReuse::Branch;

/// Does certificate r prove its branch's point the global minimum of f at p's pose? Then p holds
/// that point, computed by the full check's arithmetic (the region tests strictly inside, by
/// 2 kSlack, where the full check accepts kSlack outside).
bool certified(PairProblem& p, const ContactReuse& r) {
  const Shape& s = p.s;
  const double change =
      norm(p.delta - r.delta) + s.bounding * (norm(p.a - r.a) + norm(p.b - r.b));
  const double sa = r.sa, sb = r.sb, inner = s.cos_alpha + 2.0 * kSlack;
  double edge = 0;
  if (r.branch == Branch::CapCap) {
    const auto inside = [&](const Vec3& n) {
      return sa * dot(n, p.a) > inner && -sb * dot(n, p.b) > inner;
    };
    if (!inside(r.normal)) return false;
    cap_cap_branch(p, sa, sb);
    if (!(p.best > 0 && p.best < kInf && inside(p.best_n))) return false;
    edge = cap_cap_edge(p, sa, sb);
  } else {
    const double toward = r.toward;
    const bool ball_a = toward > 0;
    const Vec3 &aball = ball_a ? p.a : p.b, &acirc = ball_a ? p.b : p.a;
    const auto inside = [&](const Vec3& n) {
      const Vec3 o = toward * n;
      const double rim_c = -sb * dot(o, acirc);
      return sa * dot(o, aball) > inner && rim_c > 2.0 * kSlack && rim_c < s.cos_alpha - 2.0 * kSlack;
    };
    if (!inside(r.normal)) return false;
    cap_rim(p, ball_a ? p.xa : p.xb, aball, ball_a ? p.xb : p.xa, acirc, toward, {sa, sb, 1.0, 1.0});
    if (!(p.best > 0 && p.best < kInf && inside(p.best_n))) return false;
    edge = cap_rim_edge(p, toward, sa, sb);
  }
  return p.best < std::min(edge - 2.0 * change, r.floor - change) - kReuseRound;
}

/// After a certificate that could not be made or served no step: 1, 2, 4, ... 32 full checks
/// before the next attempt (a served one resets the count).
void back_off(ContactReuse& reuse) {
  reuse.wait = static_cast<std::uint8_t>(1u << reuse.misses);
  if (reuse.misses < 5) ++reuse.misses;
}

/// A certificate for the full check's result cg when its winner is a cap-cap branch or the
/// nearest-point cap-rim candidate itself (not a neighbouring family's candidate).
void certify(const Shape& s, const Pose& a, const Pose& b, const ContactGeometry& cg,
             ContactReuse& reuse) {
  PairProblem q = pair_problem(s, a, b);
  ContactReuse m = reuse;
  double edge = 0;
  if (cg.feature_a == Feature::Cap && cg.feature_b == Feature::Cap) {
    m.branch = Branch::CapCap;
    m.sa = static_cast<signed char>(sgn(dot(cg.normal, q.a)));
    m.sb = static_cast<signed char>(sgn(-dot(cg.normal, q.b)));
    cap_cap_branch(q, m.sa, m.sb);
    edge = cap_cap_edge(q, m.sa, m.sb);
  } else if ((cg.feature_a == Feature::Cap && cg.feature_b == Feature::Rim) ||
             (cg.feature_a == Feature::Rim && cg.feature_b == Feature::Cap)) {
    m.branch = Branch::CapRim;
    m.toward = cg.feature_a == Feature::Cap ? 1 : -1;
    const bool ball_a = m.toward > 0;
    const Vec3 &aball = ball_a ? q.a : q.b, &acirc = ball_a ? q.b : q.a;
    const Vec3 o = double(m.toward) * cg.normal;
    m.sa = static_cast<signed char>(sgn(dot(o, aball)));
    m.sb = static_cast<signed char>(sgn(-dot(o, acirc)));
    cap_rim(q, ball_a ? q.xa : q.xb, aball, ball_a ? q.xb : q.xa, acirc, m.toward,
            {double(m.sa), double(m.sb), 1.0, 1.0});
    edge = cap_rim_edge(q, m.toward, m.sa, m.sb);
  } else {
    return;
  }
  const Vec3 n = q.best_n;
  if (!(q.best == cg.overlap && n.x == cg.normal.x && n.y == cg.normal.y && n.z == cg.normal.z))
    return;
  m.normal = n;
  m.delta = q.delta;
  m.a = q.a;
  m.b = q.b;
  // A floor above the region's edge never decides (the edge moves as f does): search to there.
  const double ceiling = std::min(cg.overlap + kReuseCeiling, edge);
  m.floor = other_stationary_floor(q, m, cg.overlap, ceiling);
  if (m.floor > cg.overlap) {
    m.used = 0;
    reuse = m;
  } else {
    back_off(reuse);
  }
}
}  // namespace

ContactGeometry biconvex_pair_reusing(const TabletConstants& s, const Pose& a, const Pose& b,
                                      ContactReuse& reuse, bool& reused) {
  reused = false;
  if (reuse.branch != Branch::None) {
    PairProblem p = pair_problem(s, a, b);
    if (certified(p, reuse)) {
      reused = true;
      reuse.used = 1;
      reuse.misses = 0;
      return finish_pair(p);
    }
    if (!reuse.used) back_off(reuse);  // a certificate that served no step
  }
  const ContactGeometry cg = biconvex_pair(s, a, b);
  reuse.branch = Branch::None;
  if (reuse.wait > 0) {  // the last certificates were not worth their cost: try again later
    --reuse.wait;
    return cg;
  }
  if (cg.overlap > 0) certify(s, a, b, cg, reuse);
  return cg;
}

ContactGeometry biconvex_plane(const TabletConstants& s, const Pose& a, const Vec3& origin,
                               const Vec3& up) {
  const Vec3 ax = unit(body_z(a.q));
  const Vec3 n = -up;  // tablet -> wall
  ContactGeometry cg;
  cg.overlap = s.phi(dot(n, ax)) - dot(up, a.x - origin);
  cg.normal = n;
  cg.feature_a = feature_at(s, dot(n, ax));
  cg.feature_b = Feature::Plane;
  cg.radius_a = radius_of(s, cg.feature_a);
  cg.radius_b = kInf;
  cg.point_unique = cg.feature_a != Feature::Band;  // a band lies along a line
  const Vec3 deepest = a.x + support_point(s, ax, n);
  cg.point = deepest + (0.5 * cg.overlap) * up;
  return cg;
}

ContactGeometry biconvex_cylinder(const TabletConstants& s, const Pose& a, const Vec3& centre,
                                  const Vec3& axis, double radius) {
  // overlap = max over the tablet of the distance rho from the axis, minus R:
  //   max rho = max over unit u normal to the axis of G(u) = u . w + phi(u . a),
  // w the centroid's radial offset: a 1-D maximisation in the angle of u.
  const Vec3 e = unit(axis);
  const Vec3 ax = unit(body_z(a.q));
  const Vec3 w = perp_to(a.x - centre, e);
  const double lw = norm(w);
  const Vec3 e1 = lw > 1e-300 ? (1.0 / lw) * w : any_perp(e);
  const Vec3 e2 = cross(e, e1);
  const auto u_at = [&](double t) { return std::cos(t) * e1 + std::sin(t) * e2; };
  const auto big_g = [&](double t) {
    const Vec3 u = u_at(t);
    return dot(u, w) + s.phi(dot(u, ax));
  };
  double best_t = 0.0, best = big_g(0.0);
  const auto consider = [&](double t) {
    const double v = big_g(t);
    if (v > best) { best = v; best_t = t; }
  };
  // Caps: the ball's centre's radial direction (a ball against the cylinder).
  for (double sc : {1.0, -1.0}) {
    const Vec3 wc = perp_to(a.x - (s.d * sc) * ax - centre, e);
    if (norm(wc) > 1e-300) consider(std::atan2(dot(wc, e2), dot(wc, e1)));
  }
  // Rims: G_rim(t) = u . (w + sr h_b P a) + r_b sqrt(1 - (u . a)^2); safeguarded Newton from
  // the best cap/centroid angle (G is dominated by |w| cos t, strongly concave near t = 0).
  const double a1 = dot(ax, e1), a2 = dot(ax, e2);
  for (double sr : {1.0, -1.0}) {
    const Vec3 wr = w + (s.hb * sr) * perp_to(ax, e);
    const double w1 = dot(wr, e1), w2 = dot(wr, e2);
    double t = best_t;
    for (int it = 0; it < 12; ++it) {
      const double ct = std::cos(t), st = std::sin(t);
      const double c = a1 * ct + a2 * st, dc = -a1 * st + a2 * ct, ddc = -c;
      const double root = std::sqrt(std::max(1e-300, 1.0 - c * c));
      const double g1 = -w1 * st + w2 * ct - s.rb * c * dc / root;
      const double g2 = -w1 * ct - w2 * st -
                        s.rb * ((dc * dc + c * ddc) / root + c * c * dc * dc / (root * root * root));
      double step = g2 < 0 ? -g1 / g2 : (g1 > 0 ? 0.05 : -0.05);
      step = std::clamp(step, -0.2, 0.2);
      t += step;
      if (std::abs(step) < 1e-15) break;
    }
    consider(t);
  }
  const Vec3 u = u_at(best_t);
  ContactGeometry cg;
  cg.overlap = best - radius;
  cg.normal = u;
  cg.feature_a = feature_at(s, dot(u, ax));
  cg.feature_b = Feature::Cylinder;
  cg.radius_a = radius_of(s, cg.feature_a);
  cg.radius_b = -radius;  // concave
  cg.point_unique = cg.feature_a != Feature::Band;
  const Vec3 deepest = a.x + support_point(s, ax, u);
  cg.point = deepest - (0.5 * cg.overlap) * u;
  return cg;
}

}  // namespace vibrocoat::dem
