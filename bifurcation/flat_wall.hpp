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
///    non-smooth point (a near miss that touches, a tangent landing, a landing at a window edge).
/// Flights first last a whole period at Gamma = sqrt(1 + pi^2); the period-1 orbit of 2 pi
/// flights, phi* = acos(pi / Gamma), has the multiplier 1 - sqrt(Gamma^2 - pi^2).
#pragma once
#include <limits>

#include "bifurcation/poincare_map.hpp"

namespace vibrocoat::bifurcation {

/// phi_L = asin(1 / Gamma); throws MapError for Gamma <= 1 (the ball never leaves).
double flat_lift_off_phase(double gamma);
/// The gap h(D) of a flight launched at phi0 and its rate h'(D).
double flat_gap(double phi0, double gamma, double d);
double flat_gap_rate(double phi0, double gamma, double d);

struct FlatFlight {
  double duration = 0;      // D of the first impact (rad of phase)
  int near_misses = 0;      // local minima of the gap passed before it
  double impact_speed = 0;  // -h'(D), units of g / omega
  double closest_miss = std::numeric_limits<double>::infinity();  // least h at a near miss
  double d_duration_d_phi0 = 0, d_duration_d_gamma = 0;
};
/// The first impact of a flight launched at phi0 (which must lie in the lift-off window).
FlatFlight flat_first_impact(double phi0, double gamma, double max_cycles = 200);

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
  std::string classify_change(const std::string& a, const std::string& b) const override;

 private:
  double strobe_phase_, max_cycles_;
};

}  // namespace vibrocoat::bifurcation
