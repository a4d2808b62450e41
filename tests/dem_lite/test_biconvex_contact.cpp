// Fine contact detection of biconvex tablets against an oracle that shares no code with it:
// for convex bodies the penetration depth (minus the distance when separated) is
//   min over unit n of h_A(n) + h_B(-n),
// h the support function, closed form for the tablet (cap ball inside the cap's cone, else the
// rim point). The oracle minimises it in long double by brute force: a dense Fibonacci grid and
// a compass search in the smooth regions, a dense scan and golden-section search on the two band
// great circles (where the support function has a kink), and the band-band direction.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "dem_lite/biconvex_contact.hpp"
#include "dem_lite/biconvex_filter.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::dem;

namespace {

using LD = long double;
struct V {
  LD x = 0, y = 0, z = 0;
};
V operator+(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V operator-(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V operator*(LD s, V a) { return {s * a.x, s * a.y, s * a.z}; }
LD dotl(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V crossl(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V unitl(V a) { return (1.0L / std::sqrt(dotl(a, a))) * a; }
V to_ld(const Vec3& v) { return {v.x, v.y, v.z}; }

/// The tablet's symmetry axis in the world frame, from the quaternion's rotation matrix.
V axis_of(const Quat& q) {
  const LD w = q.w, x = q.x, y = q.y, z = q.z;
  return unitl({2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)});
}

/// Brute-force penetration depth of two tablets (long double).
struct Oracle {
  LD rb, hb, rc, d, cos_cone;
  explicit Oracle(const BiconvexGeometry& g) {
    rb = 0.5L * g.band_diameter;
    hb = 0.5L * g.band_thickness;
    const LD hc = g.cap_height;
    rc = (rb * rb + hc * hc) / (2 * hc);
    d = rc - hb - hc;
    cos_cone = std::sqrt(1 - (rb / rc) * (rb / rc));
  }
  /// Support function of the tablet centred at the origin with unit axis a, unit direction n.
  LD support(V a, V n) const {
    const LD c = dotl(n, a), ac = std::fabs(c);
    if (ac >= cos_cone) return rc - d * ac;  // the cap ball's support, centre at -/+ d a
    const LD rho = std::sqrt(std::max(0.0L, 1 - c * c));
    return rb * rho + hb * ac;               // the rim point
  }
  V a, b, delta;
  LD f(V n) const { return support(a, n) + support(b, (LD)-1 * n) - dotl(n, delta); }

  LD minimise_smooth(V n, LD h) const {
    LD best = f(n);
    while (h > 1e-13L) {
      const V t1 = unitl(crossl(n, std::fabs(n.x) < 0.6L ? V{1, 0, 0} : V{0, 1, 0}));
      const V t2 = crossl(n, t1);
      bool moved = false;
      V best_n = n;
      for (int k = 0; k < 8; ++k) {
        const LD ang = k * std::numbers::pi_v<LD> / 4;
        const V trial = unitl(n + h * (std::cos(ang) * t1 + std::sin(ang) * t2));
        const LD v = f(trial);
        if (v < best) { best = v; best_n = trial; moved = true; }
      }
      if (moved) n = best_n;
      else h *= 0.5L;
    }
    found(n, best);
    return best;
  }
  /// Minimum over the great circle normal to unit axis ax.
  LD minimise_circle(V ax) const {
    const V e1 = unitl(crossl(ax, std::fabs(ax.x) < 0.6L ? V{1, 0, 0} : V{0, 1, 0}));
    const V e2 = crossl(ax, e1);
    const auto at = [&](LD t) { return std::cos(t) * e1 + std::sin(t) * e2; };
    const int n = 720;
    const LD h = 2 * std::numbers::pi_v<LD> / n;
    LD best = f(at(0));
    int best_i = 0;
    for (int i = 1; i < n; ++i) {
      const LD v = f(at(i * h));
      if (v < best) { best = v; best_i = i; }
    }
    LD lo = (best_i - 1) * h, hi = (best_i + 1) * h;
    const LD gr = (std::sqrt(5.0L) - 1) / 2;
    LD x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1 = f(at(x1)), f2 = f(at(x2));
    while (hi - lo > 1e-15L) {
      if (f1 < f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - gr * (hi - lo); f1 = f(at(x1)); }
      else { lo = x1; x1 = x2; f1 = f2; x2 = lo + gr * (hi - lo); f2 = f(at(x2)); }
    }
    const V nm = at(0.5L * (lo + hi));
    const LD v = f(nm);
    found(nm, v);
    return v;
  }
  mutable LD best = 1e300L;
  mutable V best_n;
  void found(V n, LD v) const {
    if (v < best) { best = v; best_n = n; }
  }

  /// Overlap and normal of tablets at poses pa, pb.
  std::pair<double, Vec3> solve(const Pose& pa, const Pose& pb) {
    a = axis_of(pa.q);
    b = axis_of(pb.q);
    delta = to_ld(pb.x) - to_ld(pa.x);
    best = 1e300L;
    // Fibonacci grid; keep the 8 best points as starts of the compass search.
    const int n = 3000;
    std::array<std::pair<LD, V>, 8> starts;
    starts.fill({1e300L, V{}});
    const LD golden = std::numbers::pi_v<LD> * (3 - std::sqrt(5.0L));
    for (int i = 0; i < n; ++i) {
      const LD z = 1 - (2 * i + 1) / (LD)n, r = std::sqrt(1 - z * z);
      const V dir{r * std::cos(golden * i), r * std::sin(golden * i), z};
      const LD v = f(dir);
      if (v < starts.back().first) {
        starts.back() = {v, dir};
        std::sort(starts.begin(), starts.end(), [](auto& l, auto& r2) { return l.first < r2.first; });
      }
    }
    for (const auto& s : starts) minimise_smooth(s.second, 0.05L);
    minimise_circle(a);
    minimise_circle(b);
    const V ab = crossl(a, b);
    if (dotl(ab, ab) > 1e-30L) {
      found(unitl(ab), f(unitl(ab)));
      found((LD)-1 * unitl(ab), f((LD)-1 * unitl(ab)));
    }
    return {(double)best, Vec3{(double)best_n.x, (double)best_n.y, (double)best_n.z}};
  }
};

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  return normalized(Quat{nd(rng), nd(rng), nd(rng), nd(rng)});
}
Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  const Vec3 v{nd(rng), nd(rng), nd(rng)};
  return (1.0 / norm(v)) * v;
}
double angle_between(const Vec3& u, const Vec3& v) { return std::atan2(norm(cross(u, v)), dot(u, v)); }

/// B placed along direction u from A so that biconvex_pair reports `target` overlap (bisection
/// on the centre distance; the oracle then judges the pose).
Pose place(const BiconvexGeometry& g, const Pose& a, const Quat& qb, const Vec3& u, double target) {
  double lo = 0, hi = 2.0 * g.bounding_radius() + 1e-3;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double ov = biconvex_pair(g, a, {a.x + mid * u, qb}).overlap;
    (ov > target ? lo : hi) = mid;
  }
  return {a.x + 0.5 * (lo + hi) * u, qb};
}

const BiconvexGeometry kTableI{};
const double kH = 2.735e-3, kRb = 5.58e-3;

}  // namespace

TEST_SUITE("dem_lite biconvex contact") {

TEST_CASE("coaxial face to face: overlap = 5.47 mm minus the centre distance, normal along the axis") {
  const Quat tilt = normalized(Quat{0.9, 0.2, -0.3, 0.1});
  const Vec3 axis = body_z(tilt);
  for (const double dist : {5.46e-3, 5.4699e-3, 5.47e-3 - 1e-8, 5.0e-3, 5.6e-3}) {
    const ContactGeometry c = biconvex_pair(kTableI, {{0.01, 0.02, 0.03}, tilt},
                                            {Vec3{0.01, 0.02, 0.03} + dist * axis, tilt});
    // Closed forms in double: the error is rounding of mm-sized terms, ~1e-18 m.
    CHECK_NEAR(c.overlap, 5.47e-3 - dist, 0.0, 1e-15);
    CHECK(angle_between(c.normal, axis) < 1e-12);
    CHECK(c.feature() == "cap-cap");
  }
}

TEST_CASE("parallel side by side: overlap = 11.16 mm minus the distance, band-band") {
  const Quat q = axis_angle({1, 0, 0}, 0.3);
  const Vec3 axis = body_z(q), side = Vec3{0, std::cos(0.3), std::sin(0.3)};  // side . axis = 0
  REQUIRE(std::abs(dot(axis, side)) < 1e-15);
  for (const double dist : {11.159e-3, 11.16e-3 - 1e-8, 11.0e-3, 11.3e-3}) {
    const ContactGeometry c = biconvex_pair(kTableI, {{0, 0, 0}, q}, {dist * side, q});
    CHECK_NEAR(c.overlap, 11.16e-3 - dist, 0.0, 1e-15);
    CHECK(angle_between(c.normal, side) < 1e-12);
    CHECK(c.feature() == "band-band");
    CHECK_FALSE(c.point_unique);
    CHECK_NEAR(norm(c.point - 0.5 * dist * side), 0.0, 0.0, 1e-15);
  }
}

TEST_CASE("tablet on a plate: flat (2.735 mm), on its band (5.58 mm), balanced on its rim, tilted within the cap") {
  const Vec3 up{0, 0, 1};
  SUBCASE("flat") {
    const ContactGeometry c = biconvex_plane(kTableI, {{0.1, 0.2, 2.7e-3}, {}}, {0, 0, 0}, up);
    CHECK_NEAR(c.overlap, kH - 2.7e-3, 0.0, 1e-16);
    CHECK(c.feature() == "cap-plane");
    CHECK_NEAR(c.point.z, -0.5 * c.overlap, 0.0, 1e-16);
    CHECK(angle_between(c.normal, -up) < 1e-15);
  }
  SUBCASE("on its band") {
    const ContactGeometry c = biconvex_plane(kTableI, {{0, 0, 5.5e-3}, axis_angle({0, 1, 0}, std::numbers::pi / 2)}, {0, 0, 0}, up);
    CHECK_NEAR(c.overlap, kRb - 5.5e-3, 0.0, 1e-16);
    CHECK(c.feature() == "band-plane");
    CHECK_FALSE(c.point_unique);
  }
  SUBCASE("balanced on its rim and tilted within the cap cone") {
    // Rim lowest at tilt theta > alpha: depth below the centroid r_b sin + h_b cos; a tilt inside
    // the cap's cone (alpha = asin(r_b / R_c) = 20.3 deg): R_c - d cos.
    const double rc = kTableI.cap_radius(), d = kTableI.cap_centre_offset();
    for (const double theta : {0.5, 1.0, 1.4, 0.1, 0.3}) {
      const ContactGeometry c = biconvex_plane(kTableI, {{0, 0, 3e-3}, axis_angle({1, 0, 0}, theta)}, {0, 0, 0}, up);
      const bool cap = std::sin(theta) < kRb / rc;
      const double depth = cap ? rc - d * std::cos(theta) : kRb * std::sin(theta) + 1.735e-3 * std::cos(theta);
      CHECK_NEAR(c.overlap, depth - 3e-3, 0.0, 1e-16);
      CHECK(c.feature() == (cap ? "cap-plane" : "rim-plane"));
    }
  }
}

TEST_CASE("tablet against a cylinder wall: band along the axis, huge radius equals the plane, brute force over the angle") {
  const Vec3 e{0, 0, 1};
  SUBCASE("axis along the drum axis: band contact, |w| + r_b - R") {
    const ContactGeometry c = biconvex_cylinder(kTableI, {{0.09, 0.0, 0.02}, {}}, {0, 0, 0}, e, 0.1);
    CHECK_NEAR(c.overlap, 0.09 + kRb - 0.1, 0.0, 1e-16);
    CHECK(c.feature() == "band-cylinder");
    CHECK(angle_between(c.normal, {1, 0, 0}) < 1e-12);
  }
  SUBCASE("radius 1e4 m matches the tangent plane to O(size^2 / R)") {
    std::mt19937_64 rng(7);
    for (int i = 0; i < 200; ++i) {
      const Quat q = random_quat(rng);
      const double big = 1e4;
      const Pose p{{big - 3e-3, 0.0, 0.0}, q};
      const ContactGeometry cyl = biconvex_cylinder(kTableI, p, {0, 0, 0}, e, big);
      const ContactGeometry pl = biconvex_plane(kTableI, p, {big, 0, 0}, {-1, 0, 0});
      // Curvature correction <= (bounding radius)^2 / (2 R) = 1.7e-9 m.
      CHECK_NEAR(cyl.overlap, pl.overlap, 0.0, 2e-9);
      CHECK(cyl.feature_a == pl.feature_a);
    }
  }
  SUBCASE("random poses near the drum wall against a dense angular scan of the support function") {
    Oracle o(kTableI);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> ur(0.0, 1.0);
    double worst = 0;
    for (int i = 0; i < 300; ++i) {
      const Quat q = random_quat(rng);
      const double rad = 0.1, phi0 = 2 * std::numbers::pi * ur(rng);
      const double r = rad - 5.5e-3 + 5.6e-3 * ur(rng);
      const Pose p{{r * std::cos(phi0), r * std::sin(phi0), 0.01}, q};
      const ContactGeometry c = biconvex_cylinder(kTableI, p, {0, 0, 0}, e, rad);
      // Oracle: max over the angle t of u(t) . w + h(u(t)) with 4000 samples and golden refinement.
      const V ax = axis_of(q), w{p.x.x, p.x.y, 0};
      const auto big_g = [&](LD t) { const V u{std::cos(t), std::sin(t), 0}; return dotl(u, w) + o.support(ax, u); };
      const int n = 4000;
      LD best = -1e300L; int bi = 0;
      for (int k = 0; k < n; ++k) { const LD v = big_g(2 * std::numbers::pi_v<LD> * k / n); if (v > best) { best = v; bi = k; } }
      LD lo = 2 * std::numbers::pi_v<LD> * (bi - 1) / n, hi = 2 * std::numbers::pi_v<LD> * (bi + 1) / n;
      const LD gr = (std::sqrt(5.0L) - 1) / 2;
      for (int it = 0; it < 200 && hi - lo > 1e-16L; ++it) {
        const LD x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
        if (big_g(x1) > big_g(x2)) hi = x2; else lo = x1;
      }
      const double ref = (double)(big_g(0.5L * (lo + hi)) - rad);
      const LD tm = 0.5L * (lo + hi);
      // Golden section resolves the maximum to ~1e-8 rad, i.e. ~1e-17 m in the overlap.
      CHECK_NEAR(c.overlap, ref, 0.0, 1e-13);
      CHECK(angle_between(c.normal, {(double)std::cos(tm), (double)std::sin(tm), 0}) < 1e-7);
      worst = std::max(worst, std::abs(c.overlap - ref));
    }
    MESSAGE("cylinder: worst overlap error against the angular scan " << worst << " m");
  }
}

TEST_CASE("random near-touching pairs (overlap 1e-8 to 1e-4 m) match the support-function oracle, every feature pair is hit") {
  Oracle o(kTableI);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> ur(0.0, 1.0);
  std::map<std::string, int> count;
  double worst_overlap = 0, worst_normal = 0;
  const int n_random = 300;
  for (int i = 0; i < n_random + 300; ++i) {
    const Pose a{{0.001 * ur(rng), 0.002, -0.001}, random_quat(rng)};
    Quat qb = random_quat(rng);
    Vec3 u = random_unit(rng);
    // A quarter of the extra poses put both axes normal to u (bands and rims face each other),
    // the rest tilt the tablets edge-on toward u: random directions mostly meet caps.
    if (i >= n_random) {
      const Vec3 ax = body_z(a.q);
      u = (1.0 / norm(u - dot(u, ax) * ax)) * (u - dot(u, ax) * ax);
      if (i % 4 == 0) {
        const Vec3 bz = random_unit(rng);
        const Vec3 bperp = (1.0 / norm(bz - dot(bz, u) * u)) * (bz - dot(bz, u) * u);
        // Rotation taking body z to bperp.
        const Vec3 k = cross(Vec3{0, 0, 1}, bperp);
        qb = axis_angle((1.0 / norm(k)) * k, std::acos(bperp.z));
      } else {
        const double tilt = 0.4 * (ur(rng) - 0.5);
        const Vec3 k = cross(Vec3{0, 0, 1}, u);
        const Vec3 target = std::cos(tilt) * u + std::sin(tilt) * random_unit(rng);
        const Vec3 tz = (1.0 / norm(target)) * target;
        const Vec3 kk = cross(Vec3{0, 0, 1}, tz);
        (void)k;
        qb = axis_angle((1.0 / norm(kk)) * kk, std::acos(tz.z) + 0.5 * std::numbers::pi * (ur(rng) < 0.5));
      }
    }
    const double target = std::pow(10.0, -8.0 + 4.0 * ur(rng));
    const Pose b = place(kTableI, a, qb, u, target);
    const ContactGeometry c = biconvex_pair(kTableI, a, b);
    const auto [ref, ref_n] = o.solve(a, b);
    count[c.feature()]++;
    // Oracle: long double compass search to 1e-13 rad, so its overlap is exact to ~1e-20 m and
    // its normal to ~1e-9 rad (the depth is quadratic in the angle: sqrt(2 * 1e-21 m / 1e-3 m)).
    CHECK_NEAR(c.overlap, ref, 0.0, 1e-12);
    const double dn = angle_between(c.normal, ref_n);
    CHECK_MESSAGE(dn < 1e-8, "normal off by " << dn << " rad, feature " << c.feature());
    worst_overlap = std::max(worst_overlap, std::abs(c.overlap - ref));
    worst_normal = std::max(worst_normal, dn);
    CHECK(c.overlap > 0);
  }
  MESSAGE("pairs: worst overlap error " << worst_overlap << " m, worst normal error " << worst_normal << " rad");
  for (const auto& [k, v] : count) MESSAGE(k << ": " << v);
  for (const char* f : {"cap-cap", "cap-rim", "rim-rim", "cap-band", "rim-band", "band-band"}) {
    const std::string name = f;
    std::string swapped = name.substr(name.find('-') + 1) + "-" + name.substr(0, name.find('-'));
    CHECK_MESSAGE(count[name] + (swapped == name ? 0 : count[swapped]) >= 10, name << " hit " << count[name] << " + " << count[swapped]);
  }
}

TEST_CASE("separated pairs: overlap is negative and no less than minus the distance (oracle), (A,B) and (B,A) agree with opposite normals, a common rigid motion changes nothing") {
  Oracle o(kTableI);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ur(0.0, 1.0);
  int exact = 0;
  for (int i = 0; i < 200; ++i) {
    const Pose a{{0, 0, 0}, random_quat(rng)};
    const Quat qb = random_quat(rng);
    const Vec3 u = random_unit(rng);
    // Gap 1e-7 to 1e-3 m: place() targets a negative overlap.
    const double gap = std::pow(10.0, -7.0 + 4.0 * ur(rng));
    const Pose b = place(kTableI, a, qb, u, -gap);
    const ContactGeometry ab = biconvex_pair(kTableI, a, b), ba = biconvex_pair(kTableI, b, a);
    const auto [ref, ref_n] = o.solve(a, b);
    // A separated pair stops at the first separating direction: the gap along it lies between
    // zero and the distance (exactly minus the distance when caps or bands are closest).
    CHECK(ab.overlap < 0);
    CHECK(ab.overlap >= ref - 1e-12);  // the oracle's resolution, as for contacts
    if (std::abs(ab.overlap - ref) < 1e-12) ++exact;
    // Swapping the bodies is the same minimisation with n -> -n: equal to rounding.
    CHECK_NEAR(ba.overlap, ab.overlap, 0.0, 1e-17);
    CHECK(angle_between(ba.normal, -ab.normal) < 1e-9);
    CHECK(ba.feature_a == ab.feature_b);
    CHECK(ba.feature_b == ab.feature_a);
  }
  MESSAGE("separated: " << exact << " of 200 exactly minus the distance");
  CHECK(exact > 50);
  // Rigid motion: rotate both poses about an arbitrary point and translate; overlap invariant,
  // normal and point rotated (rounding of mm-sized terms after a rotation: ~1e-17 m).
  for (int i = 0; i < 200; ++i) {
    const Pose a{{0.001, 0, 0}, random_quat(rng)};
    const Pose b = place(kTableI, a, random_quat(rng), random_unit(rng), std::pow(10.0, -8.0 + 4.0 * ur(rng)));
    const Quat r = random_quat(rng);
    const Vec3 t{0.05, -0.02, 0.07};
    const auto move = [&](const Pose& p) { return Pose{rotate(r, p.x) + t, r * p.q}; };
    const ContactGeometry c0 = biconvex_pair(kTableI, a, b), c1 = biconvex_pair(kTableI, move(a), move(b));
    CHECK_NEAR(c1.overlap, c0.overlap, 0.0, 1e-16);
    // Normals from the rim searches' bracketed roots differ by up to ~1e-10 rad between two
    // runs (the accuracy target is 1e-9 rad); the point moves with them by ~1e-2 m x that.
    CHECK(angle_between(c1.normal, rotate(r, c0.normal)) < 1e-9);
    CHECK_NEAR(norm(c1.point - (rotate(r, c0.point) + t)), 0.0, 0.0, 1e-11);
    CHECK(c1.feature() == c0.feature());
    const ContactGeometry ba = biconvex_pair(kTableI, b, a);
    CHECK_NEAR(ba.overlap, c0.overlap, 0.0, 1e-17);
    CHECK(angle_between(ba.normal, -c0.normal) < 1e-9);
  }
}

TEST_CASE("a certified reuse returns the full check's contact bit for bit along random small motions, and is taken (cap on cap, cap on rim)") {
  // From stacked pairs (B on A, both axes near +y, sideways offsets; the steeper tilts put a rim
  // of one tablet on the other's cap), random small motions per step; at every step the reusing
  // check (with its certificate carried along) against a fresh full check, every field compared
  // exactly (tolerance 0). Reuse fractions are counted per certificate branch.
  const TabletConstants tc(kTableI);
  using Branch = ContactReuse::Branch;
  struct Counts {
    long pairs = 0, steps = 0, reused = 0;
  };
  std::map<Branch, Counts> by;  // by the branch of the pair's first certificate
  long mismatches = 0;
  const auto run = [&](std::uint64_t seed, double max_tilt, double offset) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ur(-1.0, 1.0);
    for (int i = 0; i < 200; ++i) {
      const auto tilted = [&](double t) {
        return axis_angle(random_unit(rng), t * ur(rng)) * axis_angle({1, 0, 0}, -0.5 * std::numbers::pi);
      };
      Pose a{{0.001 * ur(rng), 0.0, 0.001 * ur(rng)}, tilted(0.3)};
      const Vec3 side{offset * ur(rng), 1.0, offset * ur(rng)};
      Pose b = place(kTableI, a, tilted(max_tilt), (1.0 / norm(side)) * side,
                     std::pow(10.0, -7.0 + 3.0 * (0.5 + 0.5 * ur(rng))));
      ContactReuse reuse;
      bool reused = false;
      const ContactGeometry first = biconvex_pair_reusing(tc, a, b, reuse, reused);
      CHECK_FALSE(reused);
      if (reuse.branch == Branch::None) continue;
      Counts& c = by[reuse.branch];
      ++c.pairs;
      CHECK(first.feature() == (reuse.branch == Branch::CapCap ? "cap-cap" : reuse.toward > 0 ? "cap-rim" : "rim-cap"));
      // Per step: translations up to 2e-7 m, rotations up to 4e-5 rad (1 m/s, 20 rad/s at dt 2e-6 s).
      for (int k = 0; k < 60; ++k) {
        a.x += 2e-7 * Vec3{ur(rng), ur(rng), ur(rng)};
        b.x += 2e-7 * Vec3{ur(rng), ur(rng), ur(rng)};
        a.q = normalized(axis_angle(random_unit(rng), 4e-5 * ur(rng)) * a.q);
        b.q = normalized(axis_angle(random_unit(rng), 4e-5 * ur(rng)) * b.q);
        const ContactGeometry full = biconvex_pair(tc, a, b);
        const ContactGeometry got = biconvex_pair_reusing(tc, a, b, reuse, reused);
        ++c.steps;
        c.reused += reused;
        const bool same = got.overlap == full.overlap && got.normal.x == full.normal.x &&
                          got.normal.y == full.normal.y && got.normal.z == full.normal.z &&
                          got.point.x == full.point.x && got.point.y == full.point.y &&
                          got.point.z == full.point.z && got.feature() == full.feature() &&
                          got.point_unique == full.point_unique && got.radius_a == full.radius_a &&
                          got.radius_b == full.radius_b;
        mismatches += !same;
      }
    }
  };
  run(4242, 0.3, 0.004);  // nearly parallel: cap on cap
  run(777, 1.1, 0.003);   // B tilted up to 63 deg: its rim on A's cap, or A's rim on B's cap
  CHECK(mismatches == 0);
  const Counts cc = by[Branch::CapCap], cr = by[Branch::CapRim];
  MESSAGE("cap-cap pairs " << cc.pairs << ", steps reused " << cc.reused << " of " << cc.steps
                           << "; cap-rim pairs " << cr.pairs << ", steps reused " << cr.reused
                           << " of " << cr.steps);
  CHECK(cc.pairs > 50);
  CHECK(cc.reused > cc.steps / 2);
  CHECK(cr.pairs > 50);
  CHECK(cr.reused > cr.steps / 2);
}

TEST_CASE("separating-axis test: false along every direction for pairs the oracle finds in contact, true along the oracle's normal for separated pairs") {
  // The oracle's depth is min over n of f(n): positive means no direction separates, negative
  // means its minimiser does (by its margin |ref|, far above rounding for gaps >= 1e-8 m).
  Oracle o(kTableI);
  std::mt19937_64 rng(314);
  std::uniform_real_distribution<double> ur(0.0, 1.0);
  int touching = 0, separated = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose a{{0.001, -0.002, 0.0005}, random_quat(rng)};
    const double target = (i % 2 ? 1.0 : -1.0) * std::pow(10.0, -8.0 + 4.0 * ur(rng));
    const Pose b = place(kTableI, a, random_quat(rng), random_unit(rng), target);
    const auto [ref, ref_n] = o.solve(a, b);
    if (ref > 0) {
      ++touching;
      const Vec3 d = b.x - a.x;
      CHECK_FALSE(biconvex_separated_along(kTableI, a, b, (1.0 / norm(d)) * d));
      CHECK_FALSE(biconvex_separated_along(kTableI, a, b, ref_n));
      CHECK_FALSE(biconvex_separated_along(kTableI, a, b, biconvex_pair(kTableI, a, b).normal));
      for (int k = 0; k < 50; ++k) CHECK_FALSE(biconvex_separated_along(kTableI, a, b, random_unit(rng)));
    } else {
      ++separated;
      CHECK(biconvex_separated_along(kTableI, a, b, ref_n));
      // The fine detection's normal of a separated pair separates too (its gap is negative).
      CHECK(biconvex_separated_along(kTableI, a, b, biconvex_pair(kTableI, a, b).normal));
    }
  }
  CHECK(touching > 100);
  CHECK(separated > 100);
}

TEST_CASE("enhanced intermediate filter never rejects a pair or wall contact that the fine detection finds in contact") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ur(-1.0, 1.0), u01(0.0, 1.0);
  int contacts = 0, rejected_bounding = 0, rejected_caps = 0, fine = 0;
  const int n = 20000;
  for (int i = 0; i < n + 2000; ++i) {
    const Pose a{{0, 0, 0}, random_quat(rng)};
    Pose b;
    if (i < n) {  // uniform in a 24 mm box: mostly separated, many near
      b = {{12e-3 * ur(rng), 12e-3 * ur(rng), 12e-3 * ur(rng)}, random_quat(rng)};
    } else {      // touching to 1e-12 .. 1e-4 m
      b = place(kTableI, a, random_quat(rng), random_unit(rng), std::pow(10.0, -12.0 + 8.0 * u01(rng)));
    }
    const bool touch = biconvex_pair(kTableI, a, b).overlap >= 0;
    const FilterStage with_caps = biconvex_pair_filter(kTableI, a, b, true);
    const FilterStage bounding_only = biconvex_pair_filter(kTableI, a, b, false);
    if (i < n) {
      rejected_bounding += with_caps == FilterStage::BoundingSphere;
      rejected_caps += with_caps == FilterStage::CapSpheres;
      fine += with_caps == FilterStage::Fine;
    }
    if (touch) {
      ++contacts;
      CHECK(with_caps == FilterStage::Fine);
      CHECK(bounding_only == FilterStage::Fine);
    }
    CHECK(biconvex_pair_filter(kTableI, b, a) == with_caps);
  }
  MESSAGE("box sample: bounding-sphere rejects " << rejected_bounding << ", cap-sphere rejects "
          << rejected_caps << ", reach fine " << fine << "; contacts " << contacts);
  CHECK(contacts > 2000);
  // Each stage does reject something in this sample (otherwise the check above proves nothing).
  CHECK(rejected_bounding > 0);
  CHECK(rejected_caps > 0);

  // Walls: random poses near the plane z = 0 and near the inside of a 0.1 m cylinder.
  int wall_contacts = 0, wall_caps = 0;
  for (int i = 0; i < 20000; ++i) {
    const Quat q = random_quat(rng);
    const Pose p{{0.0, 0.0, 7e-3 * u01(rng) - 5e-4}, q};
    const bool touch = biconvex_plane(kTableI, p, {0, 0, 0}, {0, 0, 1}).overlap >= 0;
    const FilterStage st = biconvex_plane_filter(kTableI, p, {0, 0, 0}, {0, 0, 1});
    wall_caps += st == FilterStage::CapSpheres;
    if (touch) { ++wall_contacts; CHECK(st == FilterStage::Fine); }
    const double r = 0.1 - 7e-3 * u01(rng) + 5e-4, ang = 6.283 * u01(rng);
    const Pose pc{{r * std::cos(ang), r * std::sin(ang), 0.0}, q};
    const bool touch_c = biconvex_cylinder(kTableI, pc, {0, 0, 0}, {0, 0, 1}, 0.1).overlap >= 0;
    const FilterStage sc = biconvex_cylinder_filter(kTableI, pc, {0, 0, 0}, {0, 0, 1}, 0.1);
    wall_caps += sc == FilterStage::CapSpheres;
    if (touch_c) { ++wall_contacts; CHECK(sc == FilterStage::Fine); }
  }
  CHECK(wall_contacts > 5000);
  CHECK(wall_caps > 0);
}

TEST_CASE("the cap-sphere stage's closed form decides as the 8 explicit sphere-sphere checks") {
  // The reference: each of the 8 sphere pairs (bounding-cap, cap-bounding, cap-cap) checked as
  // centre distance against the radii, as the article states the stage.
  const TabletConstants t(kTableI);
  const auto meet = [](const Vec3& c1, double r1, const Vec3& c2, double r2) {
    const Vec3 d = c2 - c1;
    return dot(d, d) <= (r1 + r2) * (r1 + r2);
  };
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> ur(-1.0, 1.0);
  int passed = 0, rejected = 0;
  for (int i = 0; i < 40000; ++i) {
    const Pose a{{0, 0, 0}, random_quat(rng)};
    const Pose b{{11.7e-3 * ur(rng), 11.7e-3 * ur(rng), 11.7e-3 * ur(rng)}, random_quat(rng)};
    if (biconvex_pair_filter(t, a, b, false) != FilterStage::Fine) continue;  // bounding stage
    const Vec3 za = body_z(a.q), zb = body_z(b.q);
    const Vec3 ca[2] = {a.x - t.d * za, a.x + t.d * za}, cb[2] = {b.x - t.d * zb, b.x + t.d * zb};
    bool all = true;
    for (int s = 0; s < 2; ++s)
      all = all && meet(a.x, t.bounding, cb[s], t.rc) && meet(ca[s], t.rc, b.x, t.bounding) &&
            meet(ca[s], t.rc, cb[0], t.rc) && meet(ca[s], t.rc, cb[1], t.rc);
    const FilterStage st = biconvex_pair_filter(t, a, b, true);
    CHECK((st == FilterStage::Fine) == all);
    (all ? passed : rejected) += 1;
  }
  CHECK(passed > 1000);  // both outcomes are sampled
  CHECK(rejected > 1000);
}

TEST_CASE("deep overlaps (coincident and 1 mm apart centroids) match the oracle") {
  // Not a DEM state, but the contract holds for every pose: the rim searches run unpruned.
  Oracle o(kTableI);
  std::mt19937_64 rng(31);
  for (int i = 0; i < 40; ++i) {
    const Pose a{{0, 0, 0}, random_quat(rng)};
    const Pose b{(i % 2 ? 1e-3 : 0.0) * random_unit(rng), random_quat(rng)};
    const ContactGeometry c = biconvex_pair(kTableI, a, b);
    CHECK_NEAR(c.overlap, o.solve(a, b).first, 0.0, 1e-12);  // the oracle's resolution
  }
}

}
