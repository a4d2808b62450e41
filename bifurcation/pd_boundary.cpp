#include "bifurcation/pd_boundary.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include <fmt/format.h>

namespace vibrocoat::bifurcation {

PeriodicOrbit settle_on_orbit(const PoincareMap& map, const Vec& x0, double lambda,
                              int transient, int period) {
  Vec x = x0;
  try {
    for (int k = 0; k < transient; ++k) x = map.step(x, lambda, MapRequest{}).x;
  } catch (const MapError&) {
    PeriodicOrbit none;
    none.lambda = lambda;
    return none;
  }
  PeriodicOrbit orbit = find_periodic_orbit(map, x, lambda, period);
  if (orbit.converged) evaluate_orbit(map, orbit);
  return orbit;
}

std::vector<BoundaryPoint> period_doubling_boundary(const MapFamily& family,
                                                    const std::vector<double>& second_values,
                                                    const Vec& x0, double lambda_start,
                                                    int transient,
                                                    const ContinuationOptions& options,
                                                    int threads) {
  const int count = static_cast<int>(second_values.size());
  std::vector<BoundaryPoint> out(second_values.size());
  // A stop inside one value's continuation cannot leave the parallel loop: it is recorded, the
  // values not started yet are skipped, and it is thrown again after the loop.
  std::atomic<bool> cancelled{false};
  std::string cancelled_what;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (int i = 0; i < count; ++i) {
    BoundaryPoint& b = out[i];
    b.second = second_values[i];
    if (cancelled || (options.stop_requested && options.stop_requested())) {
      cancelled = true;
      continue;
    }
    try {
      const auto map = family(b.second);
      const PeriodicOrbit start = settle_on_orbit(*map, x0, lambda_start, transient);
      if (!start.converged) {
        b.note = "no period-1 orbit at the start value";
        continue;
      }
      const Branch br = continue_branch(*map, start, options);
      for (const auto& sp : br.special) {
        const bool smooth = sp.type == PointType::PeriodDoubling;
        const bool flip = sp.jump == MultiplierJump::AcrossMinusOne;
        if (!smooth && !flip) continue;
        b.found = true;
        b.type = sp.type;
        b.lambda = sp.lambda;
        b.lambda_lo = sp.lambda_lo;
        b.lambda_hi = sp.lambda_hi;
        b.converged = sp.converged;
        b.multiplier = sp.multiplier.real();
        break;
      }
      if (!b.found) b.note = "no period doubling on the branch (" + br.end_reason + ")";
    } catch (const Cancelled& e) {
      if (!cancelled.exchange(true)) cancelled_what = e.what();
    } catch (const std::exception& e) {
      b.note = e.what();
    }
  }
  if (cancelled)
    throw Cancelled(cancelled_what.empty() ? "stopped between the boundary's values"
                                           : cancelled_what);
  return out;
}

namespace {

/// Q(x, lambda; mu) = (x, lambda) + (P^k(x) - x, det(DP^k + I)): its fixed points are period
/// doublings of the family at mu.
class PeriodDoublingSystem final : public PoincareMap {
 public:
  PeriodDoublingSystem(const MapFamily& family, int period, int n)
      : family_(family), period_(period), n_(n) {}
  int dimension() const override { return n_ + 1; }
  bool is_angle(int i) const override { return i < n_ && base(mu_)->is_angle(i); }
  std::string parameter_name() const override { return "second"; }
  std::string description() const override { return "period-doubling system"; }

  MapStep step(const Vec& y, double mu, const MapRequest& request) const override {
    MapStep s;
    const Vec r = residual(y, mu, &s, request.boundaries);
    s.x = y + r;
    for (int i = 0; i < n_; ++i)
      if (is_angle(i)) s.x[i] = wrap_2pi(s.x[i]);
    if (request.jacobian) {
      s.jacobian = Mat::Identity(n_ + 1, n_ + 1);
      for (int j = 0; j <= n_; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(y[j]));
        Vec up = y, dn = y;
        up[j] += h;
        dn[j] -= h;
        s.jacobian.col(j) += (residual(up, mu) - residual(dn, mu)) / (2 * h);
      }
    }
    return s;
  }

  /// The residual; `out` (if given) gets the base orbit's signature and (if `boundaries`) its
  /// boundary quantities.
  Vec residual(const Vec& y, double mu, MapStep* out = nullptr, bool boundaries = false) const {
    const PoincareMap& m = *base(mu);
    const Iterate it = iterate_map(m, y.head(n_), y[n_], period_, true, boundaries);
    Vec r(n_ + 1);
    r.head(n_) = angle_difference(m, it.x, y.head(n_));
    r[n_] = test_period_doubling(it.monodromy);
    if (out) {
      out->signature = it.signature;
      out->boundaries = it.boundaries;
    }
    return r;
  }

  /// The base orbit's decision quantities at y (its border collisions' margins).
  std::vector<BoundaryQuantity> decisions(const Vec& y, double mu) const {
    return iterate_map(*base(mu), y.head(n_), y[n_], period_, false).decisions;
  }

  const PoincareMap* base(double mu) const {
    if (!map_ || mu != mu_) {
      map_ = family_(mu);
      mu_ = mu;
    }
    return map_.get();
  }

 private:
  const MapFamily& family_;
  int period_, n_;
  mutable std::unique_ptr<PoincareMap> map_;
  mutable double mu_ = std::nan("");
};

/// Where the curve's continuation ends without a signature change (a jump of det(DP + I): the
/// base map's Jacobian jumps there), the base orbit's decision quantity that has shrunk most
/// toward the end names the border collision it ends on (e.g. the stick/slip border of an impact);
/// it is located in mu by bisection on that quantity's sign, each trial the curve solved at fixed
/// mu by Newton from the last point on the good side (tol, or the noise floor). Returns false
/// (sp untouched) where no quantity has shrunk by 10 or the bracket cannot be set up.
bool locate_curve_end_on_decision(const PeriodDoublingSystem& q, const Branch& br, double tol, double noise_tol, SpecialPoint& sp) {
  if (br.points.size() < 3) return false;
  const BranchPoint& last = br.points.back();
  // Shrunk: against the branch's start (its end may crawl in many steps of ds_min); the secant
  // toward the zero: from the point before the last.
  const BranchPoint& back = br.points.front();
  const BranchPoint& prev = br.points[br.points.size() - 2];
  std::vector<BoundaryQuantity> dl, db, dp;
  try {
    dl = q.decisions(last.x, last.lambda);
    db = q.decisions(back.x, back.lambda);
    dp = q.decisions(prev.x, prev.lambda);
  } catch (const MapError&) {
    return false;
  }
  if (dl.size() != db.size() || dl.size() != dp.size()) return false;
  std::size_t k = dl.size();
  double best = 0.1;
  for (std::size_t i = 0; i < dl.size(); ++i) {
    const double v = dl[i].value, v0 = db[i].value;
    if (!std::isfinite(v) || !std::isfinite(v0) || v0 == 0 || (v > 0) != (v0 > 0)) continue;
    if (std::abs(v / v0) < best) {
      best = std::abs(v / v0);
      k = i;
    }
  }
  if (k == dl.size()) return false;
  const double side = dl[k].value > 0 ? 1.0 : -1.0;
  ShootingOptions so;
  so.tol = 1e-11;
  so.noise_tol = noise_tol;
  // A trial at mu: the curve's point there if it exists and keeps the quantity's side.
  auto trial = [&](const Vec& from, double mu, Vec& y, double& value) {
    const PeriodicOrbit f = find_periodic_orbit(q, from, mu, 1, so);
    if (!f.converged) return false;
    try {
      const auto d = q.decisions(f.x, mu);
      if (d.size() != dl.size() || !(d[k].value * side > 0)) return false;
      y = f.x;
      value = d[k].value;
      return true;
    } catch (const MapError&) {
      return false;
    }
  };
  // The secant's zero from the two points, overshot by its distance, is the first `bad` trial.
  // The quantity shrinks from the start toward the end: its zero lies ahead in that direction
  // (the end may turn back on itself in its last, crawling steps), within the branch's length.
  const double dir = last.lambda > back.lambda ? 1.0 : -1.0, reach = std::abs(last.lambda - back.lambda);
  const double slope = (dl[k].value - dp[k].value) / (last.lambda - prev.lambda);
  const double ahead = std::isfinite(slope) && slope != 0 ? -dl[k].value / slope * dir : 0.0;
  double good = last.lambda, bad = last.lambda + dir * std::clamp(2 * ahead, 1e-9, reach);
  Vec y_good = last.x, y;
  double v_good = dl[k].value, v = 0;
  while (trial(y_good, bad, y, v)) {
    if (std::abs(bad - last.lambda) >= reach) return false;  // no zero near the end
    good = bad;
    y_good = y;
    v_good = v;
    bad = last.lambda + std::min(2 * (bad - last.lambda) * dir, reach) * dir;
  }
  for (int i = 0; i < 100 && std::abs(bad - good) > tol; ++i) {
    const double mid = 0.5 * (good + bad);
    if (trial(y_good, mid, y, v)) {
      good = mid;
      y_good = y;
      v_good = v;
    } else {
      bad = mid;
    }
  }
  sp.type = PointType::BorderCollision;
  sp.event = dl[k].event;
  sp.lambda = good;
  sp.lambda_lo = std::min(good, bad);
  sp.lambda_hi = std::max(good, bad);
  sp.x = y_good;
  sp.boundary_residual = v_good;
  // Located where the bracket is closed and the quantity's zero, by its mean slope since the
  // start, lies within 1e-8 in the parameter (Newton on the augmented system may fail short of
  // the border).
  const double mean_slope = (v_good - db[k].value) / (good - back.lambda);
  sp.converged = std::abs(bad - good) <= tol && std::abs(v_good) <= 1e-8 * std::abs(mean_slope);
  return true;
}

}  // namespace

PeriodDoublingCurve continue_period_doubling(const MapFamily& family, const SpecialPoint& pd,
                                             double mu0, double mu_min, double mu_max,
                                             ContinuationOptions o, const std::vector<double>& at) {
  const int n = static_cast<int>(pd.x.size());
  PeriodDoublingSystem q(family, pd.period, n);
  PeriodicOrbit start;
  start.x = Vec(n + 1);
  start.x.head(n) = pd.x;
  start.x[n] = pd.lambda;
  start.lambda = mu0;
  start.period = 1;
  start.converged = true;
  o.lambda_min = mu_min;
  o.lambda_max = mu_max;
  o.detect_smooth = false;
  PeriodDoublingCurve res;
  std::vector<Vec> states;  // (x, lambda) of each curve point, for the solves at `at`
  auto base_multiplier = [&](double mu, const Vec& y, BoundaryPoint& b) {
    try {
      const Iterate it = iterate_map(*q.base(mu), y.head(n), y[n], pd.period, true);
      b.multiplier = nearest_multiplier(floquet_multipliers(it.monodromy), -1.0).real();
    } catch (const MapError& e) {
      b.converged = false;
      b.note = e.what();
    }
  };
  for (int dir : {-1, +1}) {
    o.direction = dir;
    const Branch br = continue_branch(q, start, o);
    for (size_t i = dir < 0 ? 1 : 0; i < br.points.size(); ++i) {
      const auto& p = br.points[i];
      BoundaryPoint b;
      b.second = p.lambda;
      b.lambda = b.lambda_lo = b.lambda_hi = p.x[n];
      b.found = b.converged = true;
      b.type = PointType::PeriodDoubling;
      base_multiplier(p.lambda, p.x, b);
      res.curve.push_back(b);
      states.push_back(p.x);
    }
    for (SpecialPoint sp : br.special) {
      if (sp.ends_branch && sp.type == PointType::Grazing && !sp.converged)
        locate_curve_end_on_decision(q, br, o.locate_tol, o.noise_tol, sp);
      BoundaryPoint b;
      b.second = sp.lambda;
      b.lambda = sp.x.size() > n ? sp.x[n] : std::nan("");
      b.type = sp.type;
      b.note = "the period-doubling curve meets a " + std::string(point_type_name(sp.type)) +
               (sp.event.empty() ? std::string() : ": " + sp.event) + " (" + sp.signature_before +
               " -> " + sp.signature_after +
               (sp.event.empty() ? std::string()
                                 : fmt::format("; bisected on its margin to {:.1e} in the second "
                                               "parameter, margin {:.2e} there{}",
                                               sp.lambda_hi - sp.lambda_lo, sp.boundary_residual,
                                               sp.converged ? ": located" : ": not reached")) +
               ")";
      res.curve.push_back(b);
      states.push_back(sp.x.size() > n ? sp.x : Vec(start.x));
    }
  }
  std::vector<size_t> order(res.curve.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return res.curve[a].second < res.curve[b].second; });
  std::vector<BoundaryPoint> sorted;
  for (size_t i : order) sorted.push_back(res.curve[i]);
  for (double mu : at) {
    BoundaryPoint b;
    b.second = mu;
    // The nearest point the continuation solved (its special points are not solved ones).
    size_t best = res.curve.size();
    for (size_t i = 0; i < res.curve.size(); ++i)
      if (res.curve[i].found && (best == res.curve.size() ||
                                 std::abs(res.curve[i].second - mu) < std::abs(res.curve[best].second - mu)))
        best = i;
    if (best == res.curve.size()) {
      b.note = "no curve point";
      res.at.push_back(b);
      continue;
    }
    // The continuation's own acceptance: 1e-11, or a residual stalled at the map's noise floor
    // (det(DP + I) carries the slides' integration error; without the floor a solve can stall
    // just above 1e-11 where every curve point around it was accepted).
    ShootingOptions so;
    so.tol = 1e-11;
    so.noise_tol = o.noise_tol;
    const PeriodicOrbit f = find_periodic_orbit(q, states[best], mu, 1, so);
    b.found = f.converged;
    b.converged = f.converged;
    b.type = PointType::PeriodDoubling;
    b.lambda = b.lambda_lo = b.lambda_hi = f.x[n];
    if (f.converged) base_multiplier(mu, f.x, b);
    else b.note = "Newton on the period-doubling system did not converge";
    res.at.push_back(b);
  }
  res.curve = std::move(sorted);
  return res;
}

}  // namespace vibrocoat::bifurcation
