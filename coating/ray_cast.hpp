/// Ray casting against a bed of tablets: which tablet a ray of spray reaches first, and on which
/// part of its surface. Spheres (centre, radius) and the biconvex tablet of
/// dem_lite/biconvex_geometry.hpp (centroid + unit quaternion, body z = symmetry axis).
///
/// The biconvex solid is the intersection of three convex sets (the cylinder rho <= r_b and the
/// two cap balls), so a ray meets it on the interval [max of the three entries, min of the three
/// exits] when that interval is not empty; the set whose entry is the largest is the surface the
/// ray enters through: the cylinder -> band, a ball -> cap.
///
/// The bed is looked at through a BedView (positions, optional orientations, the shape): the DEM
/// of spheres fills positions only; a DEM of biconvex tablets adds its quaternion arrays. A
/// RayGrid bins the tablets' bounding spheres in uniform cells (periodic along z) and walks a ray
/// through them cell by cell (Amanatides-Woo), so a ray tests only the tablets near its path.
#pragma once
#include <cstdint>
#include <vector>

#include "dem_lite/biconvex_geometry.hpp"
#include "dem_lite/quaternion.hpp"
#include "dem_lite/vec3.hpp"

namespace vibrocoat::coating {

using dem::Quat;
using dem::Vec3;

enum class Shape { Sphere, Biconvex };
/// The surface a ray enters a tablet through (spheres: always Whole).
enum class Surface : std::uint8_t { Whole, Cap, Band };

/// Distances along a ray (unit direction) where it enters and leaves a solid; hit = false if it
/// misses. `surface` is where it enters.
struct RayHit {
  bool hit = false;
  double t_in = 0, t_out = 0;
  Surface surface = Surface::Whole;
};

/// Ray o + t u (|u| = 1) against the sphere |x - c| <= r.
RayHit ray_sphere(const Vec3& o, const Vec3& u, const Vec3& c, double r);
/// Ray against the biconvex tablet with centroid c and orientation q (body -> world).
RayHit ray_biconvex(const Vec3& o, const Vec3& u, const Vec3& c, const Quat& q,
                    const dem::BiconvexGeometry& g);

/// A read-only view of the tablets in one frame (the caller's; the coating uses the drum frame).
/// Orientation arrays are read only when shape == Biconvex.
struct BedView {
  int n = 0;
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const double *qw = nullptr, *qx = nullptr, *qy = nullptr, *qz = nullptr;
  Shape shape = Shape::Sphere;
  double radius = 0;                 // spheres
  dem::BiconvexGeometry biconvex;    // biconvex tablets
  double length = 0;                 // periodic z extent [0, length); 0: not periodic
  double bounding_radius() const {
    return shape == Shape::Sphere ? radius : biconvex.bounding_radius();
  }
};

/// The first tablet a ray reaches: index (-1: none before t_max), distance and surface.
struct FirstHit {
  int index = -1;
  double t = 0;
  Surface surface = Surface::Whole;
};

class RayGrid {
 public:
  /// Bins the view's tablets in cells of at least one bounding diameter covering the box
  /// [x_lo, x_hi] x [y_lo, y_hi], which must hold every tablet's bounding sphere, and, if
  /// view.length > 0, the periodic z extent (at least 3 diameters, else std::invalid_argument;
  /// with length 0, z is one unbounded cell).
  RayGrid(const BedView& view, double x_lo, double x_hi, double y_lo, double y_hi);
  /// The first tablet along o + t u, 0 <= t <= t_max. The view must outlive the grid.
  FirstHit first_hit(const Vec3& o, const Vec3& u, double t_max) const;
  /// The same by testing every tablet (the reference for tests).
  FirstHit first_hit_brute_force(const Vec3& o, const Vec3& u, double t_max) const;

 private:
  RayHit test(int i, const Vec3& o, const Vec3& u) const;
  int cell(int ix, int iy, int iz) const { return (iz * ny_ + iy) * nx_ + ix; }

  const BedView& v_;
  double x_lo_, y_lo_, cx_, cy_, cz_;
  int nx_, ny_, nz_;
  bool periodic_;
  std::vector<std::int32_t> start_, items_;
};

}  // namespace vibrocoat::coating
