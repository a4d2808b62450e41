/// The article's biconvex tablet (Table I) as geometry: a cylindrical band of radius r_b and
/// thickness 2 h_b with a spherical cap of height h_c on each face. Body frame: symmetry axis =
/// body z, centroid at the origin (the body is symmetric about z = 0).
///
/// The solid is the intersection of three convex sets: the infinite cylinder rho <= r_b and the
/// two cap balls of radius R_c = (r_b^2 + h_c^2) / (2 h_c), centred on the axis at z = -/+ d with
/// d = R_c - h_b - h_c (the upper cap's ball is centred below the centroid). Each ball's sphere
/// meets the cylinder exactly at the band's edge (rho = r_b, z = +/- h_b): the rim.
/// Mass properties live with the dynamics; this header is the shape every module shares.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

namespace vibrocoat::dem {

struct BiconvexGeometry {
  double band_diameter = 11.16e-3;   // m (Table I)
  double band_thickness = 3.47e-3;   // m
  double cap_height = 1.0e-3;        // m, each face

  double band_radius() const { return 0.5 * band_diameter; }             // r_b
  double band_half_thickness() const { return 0.5 * band_thickness; }    // h_b
  double half_thickness() const { return band_half_thickness() + cap_height; }  // h_b + h_c
  double total_thickness() const { return 2.0 * half_thickness(); }      // 5.47 mm
  /// R_c = (r_b^2 + h_c^2) / (2 h_c).
  double cap_radius() const {
    const double rb = band_radius(), hc = cap_height;
    return (rb * rb + hc * hc) / (2.0 * hc);
  }
  /// d: the upper cap's ball is centred at (0, 0, -d), the lower one's at (0, 0, +d).
  double cap_centre_offset() const { return cap_radius() - half_thickness(); }
  /// Radius of the smallest sphere about the centroid that holds the tablet (the rim's distance).
  double bounding_radius() const {
    const double rb = band_radius(), hb = band_half_thickness();
    return std::max(std::sqrt(rb * rb + hb * hb), half_thickness());  // not hypot: a hot path
  }
  /// V = pi r_b^2 (2 h_b) + 2 pi h_c^2 (3 R_c - h_c) / 3.
  double volume() const {
    const double pi = std::numbers::pi, rb = band_radius(), hc = cap_height;
    return pi * rb * rb * band_thickness + 2.0 * pi * hc * hc * (3.0 * cap_radius() - hc) / 3.0;
  }
  /// Diameter of the sphere of equal volume (9.424 mm for Table I).
  double equivalent_diameter() const { return std::cbrt(6.0 * volume() / std::numbers::pi); }
};

}  // namespace vibrocoat::dem
