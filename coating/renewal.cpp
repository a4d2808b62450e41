#include "coating/renewal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coating/spray.hpp"

namespace vibrocoat::coating {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// 2.5 % and 97.5 % percentiles (linear interpolation) of the finite values.
void percentiles(std::vector<double> v, double& lo, double& hi) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }),
          v.end());
  if (v.empty()) {
    lo = hi = kNaN;
    return;
  }
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const size_t i = static_cast<size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] + f * (v[i + 1] - v[i]) : v[i];
  };
  lo = at(0.025);
  hi = at(0.975);
}

/// Index of a tablet drawn for bootstrap sample b, draw k.
int draw(std::uint64_t seed, int b, int k, int n) {
  const std::uint64_t h = splitmix64(splitmix64(seed + static_cast<std::uint64_t>(b)) ^
                                     (static_cast<std::uint64_t>(k) << 1));
  return static_cast<int>(unit_double(h) * n);
}

}  // namespace

Moments moments(const std::vector<double>& v) {
  Moments m;
  m.n = static_cast<long>(v.size());
  if (v.empty()) {
    m.mean = m.std = kNaN;
    return m;
  }
  double s = 0;
  for (double x : v) s += x;
  m.mean = s / static_cast<double>(m.n);
  double q = 0;
  for (double x : v) q += (x - m.mean) * (x - m.mean);
  m.std = m.n > 1 ? std::sqrt(q / static_cast<double>(m.n - 1)) : kNaN;
  return m;
}

double cov(const std::vector<double>& v) {
  const Moments m = moments(v);
  return m.n > 1 && m.mean != 0 ? m.std / m.mean : kNaN;
}

double renewal_cov(double mu_C, double sigma_C, double mu_m, double sigma_m, double t) {
  const double a = sigma_m / mu_m, b = sigma_C / mu_C;
  return std::sqrt(mu_C / t) * std::sqrt(a * a + b * b);
}

PassStatistics pass_statistics(const std::vector<Pass>& passes) {
  PassStatistics s;
  for (size_t k = 0; k < passes.size(); ++k) {
    const Pass& p = passes[k];
    if (p.complete) {
      s.residence.push_back(p.residence());
      s.pass_mass.push_back(p.mass);
    }
    // A cycle runs from this entry to the tablet's next one; the passes are sorted by tablet.
    if (k + 1 < passes.size() && passes[k + 1].tablet == p.tablet && p.complete)
      s.cycle.push_back(passes[k + 1].enter - p.enter);
  }
  s.residence_m = moments(s.residence);
  s.pass_mass_m = moments(s.pass_mass);
  s.cycle_m = moments(s.cycle);
  return s;
}

Estimate cov_direct(const std::vector<double>& masses, int resamples, std::uint64_t seed) {
  Estimate e;
  e.value = cov(masses);
  const int n = static_cast<int>(masses.size());
  std::vector<double> boot, sample(n);
  for (int b = 0; b < resamples && n > 1; ++b) {
    for (int k = 0; k < n; ++k) sample[k] = masses[draw(seed, b, k, n)];
    boot.push_back(cov(sample));
  }
  percentiles(boot, e.lo, e.hi);
  return e;
}

namespace {

/// Count, sum and sum of squares: a tablet's rewards or cycles, so that a bootstrap sample pools
/// tablets in O(tablets).
struct Sums {
  double n = 0, s = 0, q = 0;
  void add(double x) { n += 1, s += x, q += x * x; }
  void add(const Sums& o) { n += o.n, s += o.s, q += o.q; }
  double mean() const { return s / n; }
  double variance() const { return std::max(0.0, (q - n * mean() * mean()) / (n - 1)); }
};

/// Per tablet: the sums of its complete passes' rewards and of the cycles that start at them.
void per_tablet_sums(const std::vector<Pass>& passes, int tablets, bool use_mass,
                     std::vector<Sums>& reward, std::vector<Sums>& cycle) {
  reward.assign(tablets, {});
  cycle.assign(tablets, {});
  for (size_t k = 0; k < passes.size(); ++k) {
    const Pass& p = passes[k];
    if (!p.complete) continue;
    reward[p.tablet].add(use_mass ? p.mass : p.residence());
    if (k + 1 < passes.size() && passes[k + 1].tablet == p.tablet)
      cycle[p.tablet].add(passes[k + 1].enter - p.enter);
  }
}

/// Eq. 2 from pooled sums, the cycle term times `inflation`; NaN below two of either.
double predict(const Sums& r, const Sums& c, double inflation, double t) {
  if (r.n < 2 || c.n < 2) return kNaN;
  const double a = std::sqrt(r.variance()) / r.mean(), b = std::sqrt(c.variance()) / c.mean();
  return std::sqrt(c.mean() / t) * std::sqrt(a * a + inflation * b * b);
}

/// A tablet's contribution to the variance inflation: its mean cycle and the variance of that
/// mean were its cycles independent (variance / count); only tablets with >= 3 cycles count.
struct TabletCycles {
  double mean = 0, mean_variance = 0;
  bool counted = false;
};
TabletCycles tablet_cycles(const Sums& c) {
  if (c.n < 3) return {};
  return {c.mean(), c.variance() / c.n, true};
}

/// Pooled F: the variance (n - 1) of the counted tablets' means over their mean mean_variance.
struct InflationSums {
  Sums means;
  double mean_variance = 0;
  void add(const TabletCycles& t) {
    if (!t.counted) return;
    means.add(t.mean);
    mean_variance += t.mean_variance;
  }
  double inflation() const {
    return means.n >= 3 ? means.variance() / (mean_variance / means.n) : kNaN;
  }
};

}  // namespace

namespace {

/// Eq. 2 (or Eq. 1 with use_mass) from the passes with its bootstrap interval; with_memory
/// multiplies the cycle term by the variance inflation F, recomputed in every resample.
Estimate renewal_estimate(const std::vector<Pass>& passes, int tablets, double t, bool use_mass,
                          bool with_memory, int resamples, std::uint64_t seed) {
  std::vector<Sums> reward, cycle;
  per_tablet_sums(passes, tablets, use_mass, reward, cycle);
  std::vector<TabletCycles> per(tablets);
  Sums r_all, c_all;
  InflationSums f_all;
  for (int i = 0; i < tablets; ++i) {
    per[i] = tablet_cycles(cycle[i]);
    r_all.add(reward[i]), c_all.add(cycle[i]), f_all.add(per[i]);
  }
  Estimate e;
  e.value = predict(r_all, c_all, with_memory ? f_all.inflation() : 1.0, t);
  std::vector<double> boot;
  for (int b = 0; b < resamples && tablets > 1; ++b) {
    Sums r, c;
    InflationSums f;
    for (int k = 0; k < tablets; ++k) {
      const int i = draw(seed, b, k, tablets);
      r.add(reward[i]), c.add(cycle[i]), f.add(per[i]);
    }
    boot.push_back(predict(r, c, with_memory ? f.inflation() : 1.0, t));
  }
  percentiles(boot, e.lo, e.hi);
  return e;
}

}  // namespace

Estimate cov_renewal(const std::vector<Pass>& passes, int tablets, double t, bool use_mass,
                     int resamples, std::uint64_t seed) {
  return renewal_estimate(passes, tablets, t, use_mass, false, resamples, seed);
}

CycleMemory cycle_memory(const std::vector<Pass>& passes) {
  // Successive cycles: passes k and k + 1 complete, k + 1 and k + 2 of the same tablet.
  Sums x, y;
  double xy = 0;
  for (size_t k = 0; k + 2 < passes.size(); ++k) {
    const Pass &a = passes[k], &b = passes[k + 1], &c = passes[k + 2];
    if (!a.complete || !b.complete || a.tablet != b.tablet || b.tablet != c.tablet) continue;
    const double c1 = b.enter - a.enter, c2 = c.enter - b.enter;
    x.add(c1), y.add(c2), xy += c1 * c2;
  }
  CycleMemory m;
  m.lag1_correlation =
      x.n >= 3 ? (xy - x.n * x.mean() * y.mean()) / ((x.n - 1) * std::sqrt(x.variance() * y.variance()))
               : kNaN;
  int tablets = 0;
  for (const Pass& p : passes) tablets = std::max(tablets, p.tablet + 1);
  std::vector<Sums> reward, cycle;
  per_tablet_sums(passes, tablets, false, reward, cycle);
  InflationSums f;
  for (const Sums& c : cycle) f.add(tablet_cycles(c));
  m.variance_inflation = f.inflation();
  m.tablets = static_cast<long>(f.means.n);
  return m;
}

Estimate cov_renewal_memory(const std::vector<Pass>& passes, int tablets, double t, int resamples,
                            std::uint64_t seed) {
  return renewal_estimate(passes, tablets, t, false, true, resamples, seed);
}

WindowDecay window_decay(const std::vector<Pass>& passes, int tablets, double t, int resamples,
                         std::uint64_t seed) {
  WindowDecay d;
  d.from = 0.25 * t, d.to = t;
  const double mid = 0.5 * (d.from + d.to);
  const std::vector<double> m0 = masses_at(passes, tablets, d.from),
                            m1 = masses_at(passes, tablets, mid), m2 = masses_at(passes, tablets, t);
  std::vector<double> first(tablets), second(tablets), span(tablets);
  for (int i = 0; i < tablets; ++i)
    first[i] = m1[i] - m0[i], second[i] = m2[i] - m1[i], span[i] = m2[i] - m0[i];
  // p from the span's CoV and the mean squared CoV of its halves
  const auto exponent = [](double c_span, double c_first, double c_second) {
    return std::log(c_span / std::sqrt(0.5 * (c_first * c_first + c_second * c_second))) /
           std::log(2.0);
  };
  d.cov_span.value = cov(span);
  d.exponent.value = exponent(d.cov_span.value, cov(first), cov(second));
  std::vector<double> boot_cov, boot_p, a(tablets), b(tablets), c(tablets);
  for (int r = 0; r < resamples && tablets > 1; ++r) {
    for (int k = 0; k < tablets; ++k) {
      const int i = draw(seed, r, k, tablets);
      a[k] = first[i], b[k] = second[i], c[k] = span[i];
    }
    boot_cov.push_back(cov(c));
    boot_p.push_back(exponent(boot_cov.back(), cov(a), cov(b)));
  }
  percentiles(boot_cov, d.cov_span.lo, d.cov_span.hi);
  percentiles(boot_p, d.exponent.lo, d.exponent.hi);
  return d;
}

}  // namespace vibrocoat::coating
