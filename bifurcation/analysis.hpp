/// One bifurcation study of a Poincare-map family over a parameter range: the brute-force orbit
/// diagram, then every distinct periodic orbit the diagram shows continued in both directions
/// (seeded by Newton from the diagram's states), with branch switching at each period doubling
/// onto the doubled branch (up to max_switch_period); orbits given as seeds are continued too.
/// At each end of a branch (the map jumps there, or the orbit ends) the jump is followed: the
/// map iterated from the end's orbit point just beyond it (jump_offset max(1, |lambda|) past
/// the bracket, `transient` returns dropped) settles on an attractor whose orbit, solved by
/// Newton, is continued like the diagram's (where it is new and of period <= max_seed_period):
/// the orbit the system jumps onto, which may coexist with the ended one (hysteresis) and
/// which the diagram from one start can miss.
/// What `vibrocoat bifurcation` runs.
#pragma once
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bifurcation/continuation.hpp"
#include "bifurcation/orbit_diagram.hpp"

namespace vibrocoat::bifurcation {

struct AnalysisOptions {
  double from = 1, to = 8;
  int grid_points = 281;
  int transient = 300;
  int record = 64;
  double period_tol = 1e-7;
  int max_period = 32;         // of the orbit diagram's period detection
  int max_seed_period = 8;     // orbits of longer period are not continued
  int max_switch_period = 8;   // branch switching at period doublings up to this period
  int max_branches = 24;
  double switch_offset = 1e-4; // parameter offset of the doubled-branch seed (times the range)
  double jump_offset = 1e-4;   // where a branch end's jump is followed (times max(1, |lambda|))
  Vec x0;
  /// Guesses of orbits to continue besides the diagram's (x, lambda, period; e.g. closed-form
  /// orbits the diagram's start does not reach), Newton-solved and continued first.
  std::vector<PeriodicOrbit> seeds;
  int threads = 0;
  // Confirmation of every special point by simulation (iterating the map, i.e. running the
  // model, from the orbit at the point) at lambda_lo - d and lambda_hi + d, d = confirm_offset
  // max(1, |lambda|): confirm_transient returns dropped, then `record` returns for the period.
  double confirm_offset = 5e-3;
  int confirm_transient = 1000;
  ContinuationOptions continuation;  // lambda_min/max are set to [from, to]
  /// Polled between the study's steps (after the orbit diagram, before each branch, before the
  /// confirmation) and, where continuation.stop_requested is empty, before each continuation
  /// step: returning true ends analyse() with Cancelled (continuation.hpp). Empty: never.
  std::function<bool()> stop_requested;
};

/// The attractor simulated on both sides of a special point.
struct SimulatedSides {
  double lambda_below = 0, lambda_above = 0;
  int period_below = 0, period_above = 0;  // 0: no period up to max_period (or the map failed)
  /// period_doubling: the periods are k and 2k on the two sides (either order: super- or
  /// subcritical); other types: the point's period k is seen on at least one side (an
  /// unstable orbit is not seen by simulation, so false does not refute the point).
  bool confirmed = false;
  /// A grazing located from its near-miss side (SpecialPoint::period_after > 0): where the map
  /// at the located orbit point, at fixed state, changes between the near miss's signature and
  /// another (bisected to 1e-15 relative; NaN if the two ends do not differ so), and the
  /// signatures of period_after returns 1e-6 (relative) outside the bracket on both sides.
  double direct_lambda = std::numeric_limits<double>::quiet_NaN();
  std::string direct_below, direct_above;
  bool direct_confirmed = false;  // direct_lambda within 1e-9 max(1, |lambda|) of the point
};

struct AnalysisResult {
  std::vector<OrbitColumn> diagram;
  std::vector<Branch> branches;
  std::vector<SpecialPoint> special;  // all branches, by parameter value
  std::vector<SimulatedSides> simulated;  // one per special point
  double confirm_seconds = 0;
  double diagram_seconds = 0, continuation_seconds = 0;
};

AnalysisResult analyse(const MapFactory& factory, const AnalysisOptions& options);

/// The attractor just beyond the end `sp` of a branch (sp.ends_branch, sp.beyond != 0): the map
/// iterated from sp's orbit point at jump_offset max(1, |lambda|) past the bracket, `transient`
/// returns dropped, its period detected over `record` returns and its orbit solved by Newton
/// (converged = false if none of period 1..max_seed_period, or outside [from, to]).
PeriodicOrbit attractor_beyond(const PoincareMap& map, const SpecialPoint& sp,
                               const AnalysisOptions& options);

/// Iterates the map on both sides of `sp` from its orbit point and detects the periods.
SimulatedSides simulate_both_sides(const PoincareMap& map, const SpecialPoint& sp,
                                   const AnalysisOptions& options);

/// True if the orbit through x at lambda lies on branch b (b's period divides the orbit's, and
/// the orbit passes within tol of the branch interpolated at lambda).
bool orbit_on_branch(const PoincareMap& map, const Branch& b, const PeriodicOrbit& orbit,
                     double tol = 1e-4);

}  // namespace vibrocoat::bifurcation
