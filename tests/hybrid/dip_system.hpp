// Toy systems for the event layer on the clock x' = 1, x(0) = 0 (so x = t). DipSystem: one guard
// (x - 1)^2 - d^2 that dips below zero on (1 - d, 1 + d) only, sampled further apart than the dip
// is wide, so only the dip test (the guard's rate changing sign between two samples) can find it.
// Optionally with guard rates and with the exact sign-keeping spans (|g''| = 2).
#pragma once
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "hybrid/hybrid_system.hpp"

namespace vibrocoat::test {

/// One mode, x' = 1 from x(0) = 0 (so x = t), the guards `specs`: the clock of the toy systems.
class UnitClockSystem : public hybrid::HybridSystem {
 public:
  explicit UnitClockSystem(std::vector<hybrid::GuardSpec> specs) : specs_(std::move(specs)) {}
  int mode_count() const override { return 1; }
  int dimension(int) const override { return 1; }
  void vector_field(int, double, const double*, const hybrid::Vec&, double* dxdt) const override {
    dxdt[0] = 1.0;
  }
  const std::vector<hybrid::GuardSpec>& guards(int, const hybrid::Vec&) const override {
    return specs_;
  }

 protected:
  std::vector<hybrid::GuardSpec> specs_;
};

class DipSystem final : public UnitClockSystem {
 public:
  static constexpr double kHalfWidth = 1e-3;
  DipSystem(bool with_rates, bool with_spans, double sample_step)
      : UnitClockSystem({{"dip", hybrid::Crossing::Falling}}), with_rates_(with_rates),
        with_spans_(with_spans), sample_step_(sample_step) {}
  std::string mode_name(int) const override { return "dip"; }
  void guard_values(int, double, const double* x, const hybrid::Vec&, double* g) const override {
    g[0] = (x[0] - 1) * (x[0] - 1) - kHalfWidth * kHalfWidth;
  }
  void guard_rates(int, double, const double* x, const hybrid::Vec&, double* dg) const override {
    dg[0] = 2 * (x[0] - 1);
  }
  bool has_guard_rates(int) const override { return with_rates_; }
  bool guard_values_rates_spans(int mode, double t, const double* x, const hybrid::Vec& p,
                                const double* level, double* g, double* dg, double* span,
                                double* monotone) const override {
    guard_values_and_rates(mode, t, x, p, g, dg);
    if (!with_spans_) return false;
    // v + r s - s^2 (|g''| = 2) stays positive for s below its positive root; r + 2 s keeps
    // r's sign for s < |r| / 2 at least.
    const double v = g[0] + level[0], r = dg[0];
    span[0] = v > 0 ? (r + std::sqrt(r * r + 4 * v)) / 2 * (1 - 1e-9) : 0.0;
    monotone[0] = std::fabs(r) / 2 * (1 - 1e-9);
    return true;
  }
  double sample_step(int) const override { return sample_step_; }
  hybrid::Transition reset(int, int, double, const hybrid::Vec& x,
                           const hybrid::Vec& p) const override {
    return {{{"dip", 0, false}}, 0, x, p, true};
  }

 private:
  bool with_rates_, with_spans_;
  double sample_step_;
};

/// One guard cos(t) + 1/2 sampled every 9 (x = t): falling through zero at 2 pi / 3, back at
/// 4 pi / 3, falling again at 8 pi / 3, so the samples at 0 and 9 see one sign change with three
/// crossings between them (two extrema within one sample). Spans from |g''| <= 1.
class TripleCrossingSystem final : public UnitClockSystem {
 public:
  static constexpr double kSampleStep = 9.0;
  TripleCrossingSystem() : UnitClockSystem({{"triple", hybrid::Crossing::Falling}}) {}
  std::string mode_name(int) const override { return "triple"; }
  void guard_values(int, double, const double* x, const hybrid::Vec&, double* g) const override {
    g[0] = std::cos(x[0]) + 0.5;
  }
  void guard_rates(int, double, const double* x, const hybrid::Vec&, double* dg) const override {
    dg[0] = -std::sin(x[0]);
  }
  bool has_guard_rates(int) const override { return true; }
  bool guard_values_rates_spans(int mode, double t, const double* x, const hybrid::Vec& p,
                                const double* level, double* g, double* dg, double* span,
                                double* monotone) const override {
    guard_values_and_rates(mode, t, x, p, g, dg);
    // v + r s - s^2 / 2 stays positive for s below its positive root; the rate keeps its sign
    // for s < |r|.
    const double v = g[0] + level[0], r = dg[0];
    span[0] = v > 0 ? (r + std::sqrt(r * r + 2 * v)) * (1 - 1e-9) : 0.0;
    monotone[0] = std::fabs(r) * (1 - 1e-9);
    return true;
  }
  double sample_step(int) const override { return kSampleStep; }
  hybrid::Transition reset(int, int, double, const hybrid::Vec& x,
                           const hybrid::Vec& p) const override {
    return {{{"triple", 0, false}}, 0, x, p, true};
  }
};

}  // namespace vibrocoat::test
