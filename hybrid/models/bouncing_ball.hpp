/// A ball bouncing on a fixed floor with restitution e: the test anchor of the hybrid core, with
/// closed-form impact times t_k and the Zeno accumulation time
///   t_inf = t_1 (1 + e) / (1 - e),  t_1 = sqrt(2 h / g).
/// Modes: flight (dim 2: height y, velocity v), rest (dim 0: on the floor for good).
/// Zeno policy: a rebound slower than `capture_speed` ends the bouncing (event `capture`);
/// with capture_speed = 0 the bounces go on and the simulator's Zeno guard must stop the run.
#pragma once
#include <vector>

#include "hybrid/hybrid_system.hpp"

namespace vibrocoat::hybrid::models {

struct BouncingBallParams {
  double g = 9.81, e = 0.5, capture_speed = 1e-3;
  double max_step = 0.05;  // s: guards sampled at least this often
};

class BouncingBall final : public HybridSystem {
 public:
  enum Mode : int { kFlight = 0, kRest = 1 };
  enum Event : int { kImpact = 0, kCapture = 1 };  // EventTag::kind
  explicit BouncingBall(BouncingBallParams params) : params_(params) {}

  int mode_count() const override { return 2; }
  std::string mode_name(int mode) const override { return mode == kFlight ? "flight" : "rest"; }
  int dimension(int mode) const override { return mode == kFlight ? 2 : 0; }
  void vector_field(int, double, const double* x, const Vec&, double* dxdt) const override {
    dxdt[0] = x[1];
    dxdt[1] = -params_.g;
  }
  const std::vector<GuardSpec>& guards(int mode, const Vec&) const override {
    return mode == kFlight ? flight_guards_ : rest_guards_;
  }
  void guard_values(int, double, const double* x, const Vec&, double* g) const override {
    g[0] = x[0];
  }
  bool has_guard_rates(int) const override { return true; }
  void guard_rates(int, double, const double* x, const Vec&, double* dg) const override {
    dg[0] = x[1];
  }
  Transition reset(int mode, int guard, double t, const Vec& x, const Vec& p) const override;
  double max_step(int) const override { return params_.max_step; }
  bool has_exact_flow(int mode) const override { return mode == kFlight; }
  void exact_flow(int mode, double t0, const Vec& x0, const Vec& p, double t,
                  Vec& x) const override;

 private:
  BouncingBallParams params_;
  std::vector<GuardSpec> flight_guards_{{"impact", Crossing::Falling}};
  std::vector<GuardSpec> rest_guards_{};
};

}  // namespace vibrocoat::hybrid::models
