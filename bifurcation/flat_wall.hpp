/// The flat-wall limit of the drum (MODEL.md): a completely inelastic ball on a plate vibrating
/// normal to itself, plate height Gamma sin(phi), phi = omega t, Gamma = Fr. Lengths in units of
/// g / omega^2, time as phase; gravity is -1 in these units.
///
///  - At rest the contact force is N = 1 - Gamma sin(phi): the ball leaves where N reaches 0
///    falling, phi_L = asin(1 / Gamma), and cannot rest inside the lift-off window
///    [phi_L, pi - phi_L), where N <= 0 (a ball landing there is relaunched at once).
///  - A flight launched at phi0 with the plate's velocity has the gap
///      h(D) = Gamma sin(phi0) (1 - cos D) + Gamma cos(phi0) (D - sin D) - D^2 / 2,  D = phi - phi0
///    (written without cancellation). The impact is its first positive root, found exactly:
///    h'' = Gamma sin(phi0 + D) - 1 changes sign only at the known window edges, so h' is
///    monotone between them; roots of h' split the time axis into pieces on which h is monotone,
///    and the first piece on which h reaches 0 holds the impact (TOMS 748 to full precision).
///  - The lift-off map (the frozen-position map of this translation-invariant problem) is
///    P = W o F o W: W waits at rest until the next lift-off (identity inside the window), F
///    flies to the impact. Its derivatives follow from the implicit function theorem on h = 0:
///    dD/dphi0 = -h_phi0 / h_D, dD/dGamma = -h_Gamma / h_D, and dW = 0 outside the window
///    (sticking collapses the state), dphi_L/dGamma = -1 / (Gamma sqrt(Gamma^2 - 1)).
///  - Signature of a return "F<m><R|S>": m = number of near misses (local minima of the gap
///    passed before the impact), R = relaunched at once, S = stuck and waited. A change of m is a
///    grazing bifurcation, a change of R/S a border collision (the landing crosses an edge of the
///    lift-off window).
///  - Boundary quantities of a return (MapStep::boundaries): the least gap at a near miss, the
///    squared impact speed, and N = 1 - Gamma sin(phi) at the landing; each vanishes at one kind of
///    non-smooth point (a near miss that touches, a tangent landing, a landing at a window edge);
///    the first two are the two sides of one grazing (Tangency::ExtremumTouch, EventTangent).
/// Flights first last a whole period at Gamma = sqrt(1 + pi^2); the period-1 orbit of 2 pi
/// flights, phi* = acos(pi / Gamma), has the multiplier 1 - sqrt(Gamma^2 - pi^2).
#pragma once
#include <limits>

#include "bifurcation/poincare_map.hpp"

namespace vibrocoat::bifurcation {

/// phi_L = asin(1 / Gamma); throws MapError for Gamma <= 1 (the ball never leaves).
double flat_lift_off_phase(double gamma);
/// The gap h(D) of a flight launched at phi0 with relative speed v (0: from rest) and its rate.
double flat_gap(double phi0, double gamma, double d, double v = 0);
double flat_gap_rate(double phi0, double gamma, double d, double v = 0);

struct FlatFlight {
  double duration = 0;      // D of the first impact (rad of phase)
  int near_misses = 0;      // local minima of the gap passed before it
  double impact_speed = 0;  // -h'(D), units of g / omega
  double closest_miss = std::numeric_limits<double>::infinity();  // least h at a near miss
  double d_duration_d_phi0 = 0, d_duration_d_gamma = 0, d_duration_d_v = 0;
};
/// The first impact of a flight launched at phi0 with relative speed v: from rest (v = 0,
/// phi0 in the lift-off window), or a rebound (v > 0, any phi0).
FlatFlight flat_first_impact(double phi0, double gamma, double max_cycles = 200, double v = 0);

class FlatWallMap final : public PoincareMap {
 public:
  /// `strobe_phase`: the phase of the stroboscopic records (gap at omega t = strobe_phase).
  explicit FlatWallMap(double strobe_phase = 0.0, double max_cycles = 200)
      : strobe_phase_(strobe_phase), max_cycles_(max_cycles) {}
  int dimension() const override { return 1; }
  bool is_angle(int) const override { return true; }
  std::string parameter_name() const override { return "Fr"; }
  std::string description() const override;
  MapStep step(const Vec& x, double gamma, const MapRequest& request) const override;
  PointType classify_change(const std::string& a, const std::string& b) const override;

 private:
  double strobe_phase_, max_cycles_;
};

/// The flat wall with restitution e > 0 (MODEL.md, impact section): the bouncing ball on the
/// plate. State (phi, v): the phase of an impact and the relative rebound speed just after it
/// (units g / omega; 0 if the ball stays on the plate: captured). One return: a rebound flight
/// (v > 0) to the next impact, or (v = 0) the wait at rest until the lift-off (W above) and the
/// flight from there; the new rebound is v' = e times the impact speed, captured (v' = 0) below
/// `capture` (the Zeno policy: a chattering sequence ends in contact). Derivatives by the
/// implicit function theorem on the impact, as for the lift-off map; d/dv at v = 0 is 0 (the
/// start does not depend on a rebound speed). Period-1 orbit: exists from Gamma = pi (1-e)/(1+e),
/// doubles at Gamma = sqrt((pi (1-e)/(1+e))^2 + (2 (1+e^2)/(1+e)^2)^2).
/// Signature of a return: B (rebound flight) or L<R|S> (from rest: relaunched at once or waited),
/// then the near-miss count, then C if the impact is captured.
/// The family in Fr at a fixed e (the constructor), or in e at a fixed Gamma (in_restitution):
/// e enters only the rebound v' = e times the impact speed, so dP/de = (0, impact speed), 0 when
/// captured.
class FlatImpactMap final : public PoincareMap {
 public:
  FlatImpactMap(double restitution, double capture = 1e-9, double max_cycles = 200);
  /// The map with lambda = e in (0, 1) at Gamma = Fr fixed.
  static FlatImpactMap in_restitution(double gamma, double capture = 1e-9, double max_cycles = 200);
  int dimension() const override { return 2; }
  bool is_angle(int component) const override { return component == 0; }
  std::string parameter_name() const override { return by_e_ ? "restitution" : "Fr"; }
  std::string description() const override;
  MapStep step(const Vec& x, double lambda, const MapRequest& request) const override;

 private:
  double e_, capture_, max_cycles_;
  bool by_e_ = false;  // lambda is e, at Gamma = gamma_
  double gamma_ = 0;
};

/// The closed-form period-1 orbit (phi, v) of FlatImpactMap at Gamma (the stable one: sin phi >
/// 0); empty below its existence.
Vec flat_bouncing_orbit(double restitution, double gamma);

}  // namespace vibrocoat::bifurcation
