/// The frozen-position map of the single tablet in the rocking drum at the wall position psi*
/// (MODEL.md), for mu = inf with the `stick` impact rule, where the state is the lift-off phase
/// alone (a 1-D map).
///
/// One return: start at relative rest at psi* at phase phi (waiting there until N = 0 if N > 0),
/// run the hybrid model (hybrid::Simulator, analytic backend: exact parabolic flights) to the
/// first impact and on to the next lift-off or relaunch (at the landing point psi1), and take
/// that lift-off's phase; the drift Delta psi = psi1 - psi* is reported and then dropped.
///
/// Derivative (saltation at each event by the implicit function theorem; no differences):
/// with the launch at t0 from rest at psi* (inertial X0 = rot(theta(t0)) X_wall(psi*), velocity
/// V0 = theta'(t0) k x X0, acceleration A0 = theta'' k x X0 - theta'^2 X0), the flight is
/// x(t) = X0 + V0 s + g s^2 / 2, s = t - t0, so dx/dt0 = s (A0 - g) at fixed t. Impact
/// G(t0, t1) = R - |x(t1) - C(t1)| = 0 gives dt1/dt0 = -r.s(A0 - g) / r.(v - C'), r = x - C;
/// the landing angle psi1 = angle of r about C minus theta(t1) gives dpsi1/dt0 =
/// (r x dr/dt0) / |r|^2 - theta'(t1) dt1/dt0. A relaunch at the impact ends the return at t1;
/// a rest ends it at the lift-off N_rest(t2, psi1) = 0, dt2/dt0 = -(dN/dpsi / dN/dt) dpsi1/dt0.
/// The start contributes dt0/dphi = 1/omega inside the lift-off window at psi*, 0 if it waited.
/// dP/dlambda (Fr, a/R) is a central difference (kParamDifferenceStep); the tests check dP/dphi
/// against differences.
///
/// Records (orbit diagrams): the lift-off and impact phases with the drift, and at each
/// crossing of omega t = strobe_phase the tablet's gap to the wall (m; 0 at rest), from the
/// launch point and velocity of the flight (the parabola) and the drum's centre at that time.
///
/// Signature "F<R|S>[A]": relaunched at once (R) or rested (S); A marks a return with an event
/// the model flags ambiguous (MODEL.md's singular lift-off high on the side wall).
#pragma once
#include <memory>
#include <string>

#include "bifurcation/poincare_map.hpp"
#include "hybrid/models/drum_tablet.hpp"

namespace vibrocoat::hybrid {
class Backend;
}

namespace vibrocoat::bifurcation {

enum class DrumParameter { Fr, AOverR };

struct DrumMapOptions {
  double psi_star = 0.0;
  double max_cycles = 200;  // a return longer than this fails (MapError)
  double strobe_phase = 0.0;  // stroboscopic records: the gap to the wall (m) at this phase
  double rtol = 1e-10, atol = 1e-12;  // of the analytic backend's ODE part (unused for mu = inf)
};

class DrumFrozenMap final : public PoincareMap {
 public:
  /// `base` fixes every model parameter except the one varied; mu must be inf with `stick`.
  DrumFrozenMap(const hybrid::models::DrumTabletParams& base, DrumParameter parameter,
                const DrumMapOptions& options = {});
  ~DrumFrozenMap() override;

  int dimension() const override { return 1; }
  bool is_angle(int) const override { return true; }
  std::string parameter_name() const override;
  std::string description() const override;
  MapStep step(const Vec& x, double lambda, const MapRequest& request) const override;

  hybrid::models::DrumTabletParams params_at(double lambda) const;

 private:
  const hybrid::models::DrumTablet& model_at(double lambda) const;

  hybrid::models::DrumTabletParams base_;
  DrumParameter parameter_;
  DrumMapOptions options_;
  std::unique_ptr<hybrid::Backend> backend_;
  mutable std::unique_ptr<hybrid::models::DrumTablet> model_;
  mutable double model_lambda_ = 0;
};

}  // namespace vibrocoat::bifurcation
