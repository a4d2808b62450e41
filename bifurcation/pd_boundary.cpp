#include "bifurcation/pd_boundary.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>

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
    const Vec r = residual(y, mu, &s.signature);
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
        s.jacobian.col(j) += (residual(up, mu, nullptr) - residual(dn, mu, nullptr)) / (2 * h);
      }
    }
    return s;
  }

  Vec residual(const Vec& y, double mu, std::string* signature) const {
    const PoincareMap& m = *base(mu);
    const Iterate it = iterate_map(m, y.head(n_), y[n_], period_, true);
    Vec r(n_ + 1);
    r.head(n_) = angle_difference(m, it.x, y.head(n_));
    r[n_] = test_period_doubling(it.monodromy);
    if (signature) *signature = it.signature;
    return r;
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
    for (const auto& sp : br.special) {
      BoundaryPoint b;
      b.second = sp.lambda;
      b.lambda = sp.x.size() > n ? sp.x[n] : std::nan("");
      b.type = sp.type;
      b.note = "the period-doubling curve meets a " + std::string(point_type_name(sp.type)) + " (" + sp.signature_before +
               " -> " + sp.signature_after + ")";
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
    size_t best = 0;
    for (size_t i = 0; i < res.curve.size(); ++i)
      if (res.curve[i].found &&
          std::abs(res.curve[i].second - mu) < std::abs(res.curve[best].second - mu))
        best = i;
    if (res.curve.empty() || !res.curve[best].found) {
      b.note = "no curve point";
      res.at.push_back(b);
      continue;
    }
    ShootingOptions so;
    so.tol = 1e-11;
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
