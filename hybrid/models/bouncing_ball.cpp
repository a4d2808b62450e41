#include "hybrid/models/bouncing_ball.hpp"

namespace vibrocoat::hybrid::models {

Transition BouncingBall::reset(int, int, double, const Vec& x, const Vec& p) const {
  const double rebound = -params_.e * x[1];
  Transition tr;
  tr.p = p;
  if (rebound > params_.capture_speed || params_.capture_speed == 0) {
    tr.events = {{"impact", kFlight, false, kImpact}};
    tr.mode = kFlight;
    tr.x = Vec(2);
    tr.x << 0.0, rebound;  // on the floor exactly
  } else {
    tr.events = {{"impact", kRest, false, kImpact}, {"capture", kRest, false, kCapture}};
    tr.mode = kRest;
    tr.x = Vec();
  }
  return tr;
}

void BouncingBall::exact_flow(int, double t0, const Vec& x0, const Vec&, double t, Vec& x) const {
  const double tau = t - t0;
  x.resize(2);
  x << x0[0] + x0[1] * tau - 0.5 * params_.g * tau * tau, x0[1] - params_.g * tau;
}

}  // namespace vibrocoat::hybrid::models
