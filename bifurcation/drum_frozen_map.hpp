/// The frozen-position map of the single tablet in the rocking drum at the wall position psi*
/// (MODEL.md "Poincare maps"): a section (a lift-off from psi*) and a projection, with no physics
/// of its own; the model (hybrid::models::DrumTablet) decides everything on the way.
///
/// State: the lift-off phase phi (mu = inf with the `stick` rule: every lift-off is from
/// relative rest, a 1-D map), or (phi, u) with u = dpsi/dt at lift-off (rad/s; finite mu, or
/// mu = inf with `limit`, which keep the tangential velocity at impact), for e = 0.
///
/// One return: place the tablet on the wall at psi* with dpsi/dt = u at phase phi and let the
/// model admit it (rest if u = 0 and it can rest, waiting there until it lifts off; a slide; or
/// an immediate relaunch), run it (hybrid::Simulator, analytic backend: exact parabolic
/// flights, CVODE on slides) through its first impact to the next lift-off or relaunch, and take
/// that event's phase and tangential speed; the drift Delta psi = psi1 - psi* is reported and
/// then dropped.
///
/// Jacobian dP/dx: the saltation chain of hybrid/variational.hpp along that run (the model's
/// admission, flow, guard and reset Jacobians), projected on the section at the final event.
/// At u = 0 where the wall can push (N >= 0) the start is at rest and dP/du is taken as 0:
/// exact where friction holds (a slide started at |u| -> 0 stops within a time O(u) after a
/// displacement O(u^2)); where the tablet slips at once the map is not differentiable in u
/// there (its one-sided derivatives differ) and this column is not computed. dP/dlambda (Fr,
/// a/R, mu; restitution: see DrumParameter) is a central difference (kParamDifferenceStep; one-sided next to a signature
/// change or a jump, shooting.cpp); the tests check dP/dx against differences of the map.
///
/// Restitution e > 0: the impact section (MODEL.md), state (phi, vn[, u]) just after an impact:
/// its phase, the relative normal speed of the rebound (0 if the impact ended in contact: a
/// capture by the Zeno policy, or e vn below capture_speed) and u as above. One return: the
/// tablet leaves psi* with (vn, u) at phase phi (DrumTablet::leave_wall; if vn = 0 it is
/// placed on the wall as for the lift-off map), and runs to its next impact, whatever happens
/// on the way (rests, slides, lift-offs); (vn', u') are read from the model's state just after
/// that impact (relative velocity of the rebound flight, of the slide, or 0 at rest). dP/dvn at
/// vn = 0 is taken as 0 (contact: the start does not depend on a rebound speed).
///
/// Records (orbit diagrams): the lift-off and impact phases with the drift, and at each
/// crossing of omega t = strobe_phase the tablet's gap to the wall (m; 0 on the wall), from the
/// first flight's exact flow.
///
/// Signature: mu = inf with `stick`, "F<R|S>[A]" (relaunched at once at the landing, R, or
/// rested, S; A marks a return with an event the model flags ambiguous: MODEL.md's singular
/// lift-off high on the side wall). Otherwise one letter per event after the first lift-off
/// (I impact, P slip, V reverse, S stick, L lift-off, R relaunch) plus A.
#pragma once
#include <memory>
#include <string>

#include "bifurcation/poincare_map.hpp"
#include "hybrid/models/drum_tablet.hpp"

namespace vibrocoat::hybrid {
class Backend;
}

namespace vibrocoat::bifurcation {

/// The varied parameter. Restitution needs e > 0 throughout (the impact section; e = 0 is the
/// lift-off map): one return holds exactly one impact, its last event, and e acts only in that
/// impact's reset, so dP/de is the reset's own dependence on e at the impact state (a central
/// difference of DrumTablet::reset in e, one-sided where e +- h changes its outcome: capture,
/// contact decision, or the coulomb surface |v_t| = mu (1 + e) v_n), projected on the section.
enum class DrumParameter { Fr, AOverR, Mu, Restitution };

struct DrumMapOptions {
  double psi_star = 0.0;
  double max_cycles = 200;  // a return longer than this fails (MapError)
  double strobe_phase = 0.0;  // stroboscopic records: the gap to the wall (m) at this phase
  double rtol = 1e-10, atol = 1e-12;  // of the analytic backend's ODE part (unused for mu = inf)
};

class DrumFrozenMap final : public PoincareMap {
 public:
  /// `base` fixes every model parameter except the one varied; with the parameter mu, base.mu
  /// must be finite, with restitution 0 < base.restitution < 1 (the value is replaced by lambda).
  DrumFrozenMap(const hybrid::models::DrumTabletParams& base, DrumParameter parameter,
                const DrumMapOptions& options = {});
  ~DrumFrozenMap() override;

  int dimension() const override { return dimension_; }
  bool is_angle(int component) const override { return component == 0; }
  std::string parameter_name() const override;
  std::string description() const override;
  MapStep step(const Vec& x, double lambda, const MapRequest& request) const override;

  hybrid::models::DrumTabletParams params_at(double lambda) const;

 private:
  const hybrid::models::DrumTablet& model_at(double lambda) const;

  hybrid::models::DrumTabletParams base_;
  DrumParameter parameter_;
  DrumMapOptions options_;
  int dimension_ = 1;
  bool impact_section_ = false;  // e > 0
  MapStep step_impact(const Vec& x, double lambda, const MapRequest& request) const;
  std::unique_ptr<hybrid::Backend> backend_;
  mutable std::unique_ptr<hybrid::models::DrumTablet> model_;
  mutable double model_lambda_ = 0;
};

/// The flat-wall bouncing ball's one-bounce-per-cycle orbit (MODEL.md, e > 0) as a guess of the
/// impact map's period-1 orbit for the drum `p`: impact phase acos(pi (1-e)/(1+e) / Fr) (the
/// stable one, sin > 0), rebound speed 2 pi e/(1+e) g/omega[, dpsi/dt 0]. Empty where that
/// orbit does not exist (Fr <= pi (1-e)/(1+e)) or e = 0.
Vec bouncing_orbit_guess(const hybrid::models::DrumTabletParams& p);

}  // namespace vibrocoat::bifurcation
