/// Maps with known bifurcations that need no ODE: the test anchors of the continuation machinery.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bifurcation/continuation.hpp"
#include "bifurcation/orbit_diagram.hpp"
#include "bifurcation/poincare_map.hpp"
#include "bifurcation/shooting.hpp"

namespace vibrocoat::bifurcation::testing {

/// x' = r x (1 - x): fixed point 1 - 1/r with multiplier 2 - r (period doubling at r = 3), the
/// period-2 orbit doubles at r = 1 + sqrt(6).
class LogisticMap final : public PoincareMap {
 public:
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "r"; }
  std::string description() const override { return "logistic map"; }
  MapStep step(const Vec& x, double r, const MapRequest& q) const override {
    MapStep s;
    s.x = Vec::Constant(1, r * x[0] * (1 - x[0]));
    s.signature.push_back('L');  // (GCC 12 -Wrestrict false positive on = "x")
    s.cycles = 1;
    if (q.jacobian) {
      s.jacobian = Mat::Constant(1, 1, r * (1 - 2 * x[0]));
      s.dparam = Vec::Constant(1, x[0] * (1 - x[0]));
    }
    return s;
  }
};

/// x' = x + lambda - x^2: fixed points x = +-sqrt(lambda) meet in a fold at lambda = 0
/// (multiplier 1); on x = +sqrt(lambda) the multiplier 1 - 2 sqrt(lambda) reaches -1 at
/// lambda = 1. dP/dlambda is left to the caller's difference (exercises that path).
class FoldMap final : public PoincareMap {
 public:
  int dimension() const override { return 1; }
  std::string parameter_name() const override { return "lambda"; }
  std::string description() const override { return "fold map"; }
  MapStep step(const Vec& x, double lambda, const MapRequest& q) const override {
    MapStep s;
    s.x = Vec::Constant(1, x[0] + lambda - x[0] * x[0]);
    s.signature.push_back('P');  // (GCC 12 -Wrestrict false positive on = "x")
    if (q.jacobian) s.jacobian = Mat::Constant(1, 1, 1 - 2 * x[0]);
    return s;
  }
};

/// A 2-D map with known multipliers: the Henon map x' = 1 - a x^2 + y, y' = b x. Its fixed point
/// doubles where the multiplier reaches -1: a = 3 (1 - b)^2 / 4.
class HenonMap final : public PoincareMap {
 public:
  explicit HenonMap(double b) : b_(b) {}
  int dimension() const override { return 2; }
  std::string parameter_name() const override { return "a"; }
  std::string description() const override { return "Henon map"; }
  MapStep step(const Vec& x, double a, const MapRequest& q) const override {
    MapStep s;
    s.x = Vec(2);
    s.x << 1 - a * x[0] * x[0] + x[1], b_ * x[0];
    s.signature.push_back('H');  // (GCC 12 -Wrestrict false positive on = "x")
    if (q.jacobian) {
      s.jacobian = Mat(2, 2);
      s.jacobian << -2 * a * x[0], 1, b_, 0;
      s.dparam = Vec(2);
      s.dparam << -x[0] * x[0], 0;
    }
    return s;
  }

 private:
  double b_;
};

/// The first special point of a type on a branch (nullptr: none).
/// Central differences of the map in component j (step h), or false if the event sequence
/// changes within the step (the map is not smooth there).
inline bool map_difference(const PoincareMap& map, const Vec& x, double lambda, int j, double h,
                    const std::string& signature, Vec& column) {
  try {
    Vec xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const MapStep up = map.step(xp, lambda, {}), dn = map.step(xm, lambda, {});
    if (up.signature != signature || dn.signature != signature) return false;
    column = angle_difference(map, up.x, dn.x) / (2 * h);
    return true;
  } catch (const MapError&) {
    return false;
  }
}

inline const SpecialPoint* first_of(const Branch& br, PointType type) {
  for (const auto& sp : br.special)
    if (sp.type == type) return &sp;
  return nullptr;
}

/// dP/dx of a 1-D angle map at (phase, lambda) and its central difference (step 1e-6), or false
/// if the map fails there or the signature changes within the difference stencil.
struct DerivativePair {
  double analytic = 0, difference = 0, dparam = 0;
};
inline bool derivative_pair(const PoincareMap& map, double phase, double lambda,
                            DerivativePair& out) {
  MapRequest jac;
  jac.jacobian = true;
  try {
    const MapStep s = map.step(Vec::Constant(1, phase), lambda, jac);
    const double h = 1e-6;
    const MapStep up = map.step(Vec::Constant(1, phase + h), lambda, {});
    const MapStep dn = map.step(Vec::Constant(1, phase - h), lambda, {});
    if (up.signature != s.signature || dn.signature != s.signature) return false;
    out.analytic = s.jacobian(0, 0);
    out.difference = wrap_pi(up.x[0] - dn.x[0]) / (2 * h);
    out.dparam = s.dparam.size() ? s.dparam[0] : 0.0;
    return true;
  } catch (const MapError&) {
    return false;
  }
}

/// Where the attractor simulated from x0 (the map iterated `transient` times, then the period
/// of the next 16 returns detected to 1e-9) stops having period k (or, with `stay_within`,
/// stops ending within that distance of x0: a jump to another orbit of the same period),
/// bisected in lambda between `with` (period k there) and `without` to 1e-12: independent of
/// the shooting and the continuation (it shares only the map).
inline double simulated_period_switch(const PoincareMap& map, const Vec& x0, int k, double with,
                                      double without, int transient = 100,
                                      double stay_within = HUGE_VAL) {
  auto has_period = [&](double lambda) {
    Vec x = x0;
    std::vector<Vec> states;
    try {
      for (int i = 0; i < transient + 16; ++i) {
        x = map.step(x, lambda, {}).x;
        if (i >= transient) states.push_back(x);
      }
    } catch (const MapError&) {
      return false;
    }
    return detect_period(map, states, 1e-9, 8) == k &&
           angle_difference(map, x, x0).lpNorm<Eigen::Infinity>() <= stay_within;
  };
  while (std::abs(without - with) > 1e-12) {
    const double mid = 0.5 * (with + without);
    (has_period(mid) ? with : without) = mid;
  }
  return 0.5 * (with + without);
}

/// Where the k returns of the map from the fixed state x0 change their event signature or jump
/// (the elapsed cycles move by more than 0.05), bisected in lambda between `with` (the returns
/// of x0 there are the reference) and `without` to 1e-12. At the located end of a branch x0 is
/// its orbit, so the map's own discontinuity is found there: independent of the shooting and
/// the continuation (it shares only the map). `sides` gets the signatures on either side.
inline double fixed_state_switch(const PoincareMap& map, const Vec& x0, int k, double with,
                                 double without, std::string* sides = nullptr) {
  const Iterate ref = iterate_map(map, x0, with, k, false);
  auto same = [&](double lambda, std::string* sig) {
    try {
      const Iterate it = iterate_map(map, x0, lambda, k, false);
      if (sig) *sig = it.signature + " (" + std::to_string(it.cycles) + ")";
      return it.signature == ref.signature && std::abs(it.cycles - ref.cycles) < 0.05;
    } catch (const MapError&) {
      return false;
    }
  };
  while (std::abs(without - with) > 1e-12) {
    const double mid = 0.5 * (with + without);
    (same(mid, nullptr) ? with : without) = mid;
  }
  if (sides) {
    std::string a, b;
    same(with, &a);
    same(without, &b);
    *sides = a + " -> " + b;
  }
  return 0.5 * (with + without);
}

/// The special point that ends the branch (nullptr if none).
inline const SpecialPoint* branch_end(const Branch& b) {
  for (const auto& sp : b.special)
    if (sp.ends_branch) return &sp;
  return nullptr;
}

/// What a located end may be: its type and a phrase its event contains.
struct EndKind {
  PointType type;
  std::string event;
};

/// The branch continued from `start` over [lo, hi] (initial direction `direction`) and the
/// special point that ends it, checked to be a solved tangency: converged, of one of `kinds`
/// (more than one where two quantities vanish at the same point), its bracket below 1e-9.
inline SpecialPoint solved_branch_end(const PoincareMap& map, const PeriodicOrbit& start,
                                      double lo, double hi, int direction,
                                      const std::vector<EndKind>& kinds) {
  ContinuationOptions o;
  o.lambda_min = lo;
  o.lambda_max = hi;
  o.direction = direction;
  const Branch branch = continue_branch(map, start, o);
  const SpecialPoint* end = branch_end(branch);
  REQUIRE(end != nullptr);
  CHECK(end->converged);
  CAPTURE(end->event);
  CHECK(std::any_of(kinds.begin(), kinds.end(), [&](const EndKind& k) {
    return end->type == k.type && end->event.find(k.event) != std::string::npos;
  }));
  CHECK(end->lambda_hi - end->lambda_lo <= 1e-9);
  return *end;
}

inline SpecialPoint solved_branch_end(const PoincareMap& map, const PeriodicOrbit& start,
                                      double lo, double hi, int direction, PointType type,
                                      const std::string& event) {
  return solved_branch_end(map, start, lo, hi, direction, {{type, event}});
}

}  // namespace vibrocoat::bifurcation::testing
