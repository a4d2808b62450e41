#include "bifurcation/analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>

#include <omp.h>

namespace vibrocoat::bifurcation {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Continues `start` both ways and joins the halves into one branch ordered along the arc.
Branch continue_both_ways(const PoincareMap& map, const PeriodicOrbit& start,
                          ContinuationOptions o, int id) {
  o.direction = -1;
  Branch back = continue_branch(map, start, o, id);
  o.direction = +1;
  Branch fwd = continue_branch(map, start, o, id);
  Branch b;
  b.id = id;
  b.period = start.period;
  b.points.assign(back.points.rbegin(), back.points.rend());
  if (!fwd.points.empty() && !b.points.empty()) b.points.pop_back();
  b.points.insert(b.points.end(), fwd.points.begin(), fwd.points.end());
  b.special = back.special;
  b.special.insert(b.special.end(), fwd.special.begin(), fwd.special.end());
  b.end_reason = "backward: " + back.end_reason + "; forward: " + fwd.end_reason;
  b.corrector_failures = back.corrector_failures + fwd.corrector_failures;
  return b;
}

}  // namespace

bool orbit_on_branch(const PoincareMap& map, const Branch& b, const PeriodicOrbit& orbit,
                     double tol) {
  // A branch of period p also carries the orbits of period k p (the same orbit, k times).
  if (b.period <= 0 || orbit.period % b.period != 0 || b.points.size() < 2) return false;
  std::vector<Vec> points;
  try {
    points = iterate_map(map, orbit.x, orbit.lambda, orbit.period, false).orbit;
  } catch (const MapError&) {
    points = {orbit.x};
  }
  for (size_t i = 0; i + 1 < b.points.size(); ++i) {
    const auto& p = b.points[i];
    const auto& q = b.points[i + 1];
    const double lo = std::min(p.lambda, q.lambda), hi = std::max(p.lambda, q.lambda);
    if (orbit.lambda < lo || orbit.lambda > hi) continue;
    const double s = hi > lo ? (orbit.lambda - p.lambda) / (q.lambda - p.lambda) : 0.5;
    const Vec x = p.x + s * angle_difference(map, q.x, p.x);
    for (const auto& y : points)
      if (angle_difference(map, y, x).lpNorm<Eigen::Infinity>() < tol) return true;
  }
  return false;
}

AnalysisResult analyse(const MapFactory& factory, const AnalysisOptions& o) {
  AnalysisResult res;
  auto t0 = std::chrono::steady_clock::now();
  OrbitDiagramOptions od;
  od.grid = linear_grid(o.from, o.to, o.grid_points);
  od.x0 = o.x0;
  od.transient = o.transient;
  od.record = o.record;
  od.period_tol = o.period_tol;
  od.max_period = o.max_period;
  od.threads = o.threads;
  od.stop_requested = o.stop_requested;
  res.diagram = orbit_diagram(factory, od);
  res.diagram_seconds = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const auto map = factory();
  ContinuationOptions co = o.continuation;
  if (!co.stop_requested) co.stop_requested = o.stop_requested;
  co.lambda_min = std::min(o.from, o.to);
  co.lambda_max = std::max(o.from, o.to);
  const double range = co.lambda_max - co.lambda_min;
  struct Seed {
    PeriodicOrbit orbit;
    int direction = 0;  // 0: both ways; +-1: away from the period doubling it was switched at
  };
  std::deque<Seed> queue;
  for (const auto& guess : o.seeds) {
    PeriodicOrbit orbit = find_periodic_orbit(*map, guess.x, guess.lambda, guess.period);
    if (orbit.converged) queue.push_back({orbit, 0});
  }
  // Seeds: the middle column of each run of equal (period, cycles) in the diagram.
  const auto& cols = res.diagram;
  for (size_t i = 0; i < cols.size();) {
    size_t j = i + 1;
    while (j < cols.size() && cols[j].period == cols[i].period &&
           std::abs(cols[j].cycles - cols[i].cycles) < 0.5)
      ++j;
    const auto& c = cols[(i + j - 1) / 2];
    if (c.period > 0 && c.period <= o.max_seed_period && !c.states.empty()) {
      PeriodicOrbit orbit = find_periodic_orbit(*map, c.states.front(), c.lambda, c.period);
      if (orbit.converged) queue.push_back({orbit, 0});
    }
    i = j;
  }
  const auto check_stop = [&o](const char* where) {
    if (o.stop_requested && o.stop_requested()) throw Cancelled(std::string("stopped ") + where);
  };
  check_stop("after the orbit diagram");
  while (!queue.empty() && static_cast<int>(res.branches.size()) < o.max_branches) {
    check_stop("between branches");
    const Seed seed = queue.front();
    queue.pop_front();
    bool covered = false;
    for (const auto& b : res.branches) covered = covered || orbit_on_branch(*map, b, seed.orbit);
    if (covered) continue;
    const int id = static_cast<int>(res.branches.size());
    Branch b;
    if (seed.direction == 0) {
      b = continue_both_ways(*map, seed.orbit, co, id);
    } else {
      ContinuationOptions one = co;
      one.direction = seed.direction;
      b = continue_branch(*map, seed.orbit, one, id);
    }
    // A branch that mostly retraces a known one (reached through a non-smooth point) is a
    // duplicate.
    int sampled = 0, known = 0;
    for (size_t k = 0; k < b.points.size(); k += 5) {
      PeriodicOrbit probe;
      probe.x = b.points[k].x;
      probe.lambda = b.points[k].lambda;
      probe.period = b.period;
      ++sampled;
      for (const auto& other : res.branches)
        if (orbit_on_branch(*map, other, probe)) { ++known; break; }
    }
    if (sampled > 0 && 2 * known > sampled) continue;
    for (const auto& sp : b.special) {
      // A grazing located from its near-miss side: the branch goes on as the near-miss orbit.
      if (sp.continues.converged)
        queue.push_front({sp.continues, sp.continues.lambda > sp.lambda ? +1 : -1});
      // A branch end: the orbit the map jumps onto just beyond it.
      if (sp.ends_branch && sp.beyond != 0) {
        PeriodicOrbit next = attractor_beyond(*map, sp, o);
        if (next.converged) queue.push_back({next, 0});
      }
      if (sp.type != PointType::PeriodDoubling || 2 * sp.period > o.max_switch_period) continue;
      PeriodicOrbit two = switch_at_period_doubling(*map, sp, o.switch_offset * range);
      if (two.converged) queue.push_front({two, two.lambda > sp.lambda ? +1 : -1});
    }
    res.branches.push_back(std::move(b));
  }
  for (const auto& b : res.branches)
    res.special.insert(res.special.end(), b.special.begin(), b.special.end());
  std::sort(res.special.begin(), res.special.end(),
            [](const SpecialPoint& a, const SpecialPoint& b) { return a.lambda < b.lambda; });
  // The same point met twice (the orbit's other phase ordering, or both halves of a branch, or
  // a period-2k branch born at a period-k orbit's non-smooth point and ending there): the
  // lowest period's is kept (e.g. the multiplier jump across -1 on the period-1 orbit where the
  // period-2 branch it gives birth to ends).
  std::vector<SpecialPoint> unique;
  for (const auto& sp : res.special) {
    bool dup = false;
    for (auto& u : unique) {
      if (u.type != sp.type || (u.period % sp.period != 0 && sp.period % u.period != 0) ||
          std::abs(u.lambda - sp.lambda) > 1e-7 * std::max(1.0, std::abs(sp.lambda)))
        continue;
      dup = true;
      if (sp.period < u.period) u = sp;
      break;
    }
    if (!dup) unique.push_back(sp);
  }
  res.special = std::move(unique);
  res.continuation_seconds = seconds_since(t0);
  check_stop("before the confirmation by simulation");
  const auto t1 = std::chrono::steady_clock::now();
  res.simulated.resize(res.special.size());
#pragma omp parallel num_threads(o.threads > 0 ? o.threads : omp_get_max_threads())
  {
    const auto local = factory();
#pragma omp for schedule(dynamic)
    for (long i = 0; i < static_cast<long>(res.special.size()); ++i)
      res.simulated[i] = simulate_both_sides(*local, res.special[i], o);
  }
  res.confirm_seconds = seconds_since(t1);
  return res;
}

namespace {

/// A grazing located from its near-miss side, checked on the map alone: period_after returns
/// from the located orbit point at fixed state, bisected in lambda between the signature of the
/// near miss and any other (the flight from there touches the wall where that changes).
void bisect_near_miss(const PoincareMap& map, const SpecialPoint& sp, SimulatedSides& s) {
  if (sp.x.size() != map.dimension()) return;
  auto near_miss = [&](double lambda) {
    Vec x = sp.x;
    std::string sig;
    for (int i = 0; i < sp.period_after; ++i) {
      const MapStep st = map.step(x, lambda, {});
      sig += (i ? "|" : "") + st.signature;
      x = st.x;
    }
    return sig;
  };
  const double d = 1e-6 * std::max(1.0, std::abs(sp.lambda));
  double lo = sp.lambda_lo - d, hi = sp.lambda_hi + d;
  try {
    s.direct_below = near_miss(lo);
    s.direct_above = near_miss(hi);
    const bool lo_near = s.direct_below == sp.signature_after;
    if (lo_near == (s.direct_above == sp.signature_after)) return;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(sp.lambda)); ++i) {
      const double mid = 0.5 * (lo + hi);
      ((near_miss(mid) == sp.signature_after) == lo_near ? lo : hi) = mid;
    }
  } catch (const MapError&) {
    return;
  }
  s.direct_lambda = 0.5 * (lo + hi);
  s.direct_confirmed =
      std::abs(s.direct_lambda - sp.lambda) <= 1e-9 * std::max(1.0, std::abs(sp.lambda));
}

/// The `record` states after `transient` returns of the map iterated from x at lambda (empty
/// where the map fails).
std::vector<Vec> settled_states(const PoincareMap& map, Vec x, double lambda, int transient,
                                int record) {
  std::vector<Vec> states;
  try {
    for (int i = 0; i < transient + record; ++i) {
      x = map.step(x, lambda, {}).x;
      if (i >= transient) states.push_back(x);
    }
  } catch (const MapError&) {
    states.clear();
  }
  return states;
}

}  // namespace

PeriodicOrbit attractor_beyond(const PoincareMap& map, const SpecialPoint& sp,
                               const AnalysisOptions& o) {
  PeriodicOrbit none;
  none.converged = false;
  if (sp.x.size() != map.dimension() || sp.beyond == 0) return none;
  const double d = o.jump_offset * std::max(1.0, std::abs(sp.lambda));
  const double lambda = sp.beyond > 0 ? std::max(sp.lambda_lo, sp.lambda_hi) + d
                                      : std::min(sp.lambda_lo, sp.lambda_hi) - d;
  if (lambda < std::min(o.from, o.to) || lambda > std::max(o.from, o.to)) return none;
  const std::vector<Vec> states = settled_states(map, sp.x, lambda, o.transient, o.record);
  if (states.empty()) return none;
  const int period = detect_period(map, states, std::max(o.period_tol, 1e-6), o.max_period);
  if (period <= 0 || period > o.max_seed_period) return none;
  return find_periodic_orbit(map, states.back(), lambda, period);
}

SimulatedSides simulate_both_sides(const PoincareMap& map, const SpecialPoint& sp,
                                   const AnalysisOptions& o) {
  SimulatedSides s;
  const double d = o.confirm_offset * std::max(1.0, std::abs(sp.lambda));
  s.lambda_below = std::min(sp.lambda_lo, sp.lambda_hi) - d;
  s.lambda_above = std::max(sp.lambda_lo, sp.lambda_hi) + d;
  // Detection tolerance: near the point the attractor converges at a rate ~ d per return.
  const double tol = std::max(o.period_tol, 1e-6);
  auto period_at = [&](double lambda) {
    if (sp.x.size() != map.dimension()) return 0;
    Vec x = sp.x;
    x[0] += 1e-6;  // off an unstable orbit
    const std::vector<Vec> states = settled_states(map, x, lambda, o.confirm_transient, o.record);
    return states.empty() ? 0 : detect_period(map, states, tol, o.max_period);
  };
  s.period_below = period_at(s.lambda_below);
  s.period_above = period_at(s.lambda_above);
  const int lo = std::min(s.period_below, s.period_above), hi = std::max(s.period_below, s.period_above);
  if (sp.type == PointType::PeriodDoubling) s.confirmed = lo > 0 && hi == 2 * lo;
  else s.confirmed = s.period_below == sp.period || s.period_above == sp.period;
  if (sp.period_after > 0) bisect_near_miss(map, sp, s);
  return s;
}

}  // namespace vibrocoat::bifurcation
