// Helpers for the drum-tablet tests: independent reference formulas (derived by hand in the test,
// not calling the model) and event-log queries.
#pragma once
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "hybrid/event_log.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/models/tablet_run.hpp"

namespace vibrocoat::test {

using hybrid::models::DrumTablet;
using hybrid::models::DrumTabletParams;

inline DrumTabletParams drum(double a_over_R, double Fr, double mu = INFINITY) {
  DrumTabletParams p;
  p.a_over_R = a_over_R;
  p.Fr = Fr;
  p.mu = mu;
  return p;
}

/// Bisection to ~1 ulp on [a, b] (f(a), f(b) of opposite signs), in long double.
inline long double bisect(const std::function<long double(long double)>& f, long double a,
                          long double b) {
  long double fa = f(a);
  for (int i = 0; i < 200; ++i) {
    const long double m = 0.5L * (a + b);
    const long double fm = f(m);
    if (m == a || m == b) break;
    if ((fm <= 0) == (fa <= 0)) { a = m; fa = fm; } else b = m;
  }
  return 0.5L * (a + b);
}

/// N/g at the bottom (psi = 0) written out by hand: cos(theta) - Fr sin(s) + Fr (a/R) cos^2(s),
/// s = omega t (the wall point's acceleration (theta'' J - theta'^2) X with X = (R, -R)).
inline long double normal_bottom_over_g(const DrumTabletParams& p, long double s) {
  const long double eps = p.a_over_R;
  return std::cos(eps * std::sin(s)) - p.Fr * std::sin(s) + p.Fr * eps * std::cos(s) * std::cos(s);
}

inline std::vector<const hybrid::EventRecord*> events_named(const hybrid::Trajectory& tr,
                                                            const std::string& name) {
  std::vector<const hybrid::EventRecord*> out;
  for (const auto& e : tr.events)
    if (e.name == name) out.push_back(&e);
  return out;
}

}  // namespace vibrocoat::test
