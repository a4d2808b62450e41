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

Estimate cov_renewal(const std::vector<Pass>& passes, int tablets, double t, bool use_mass,
                     int resamples, std::uint64_t seed) {
  // Per tablet: count, sum and sum of squares of its rewards and of its cycles, so that a
  // bootstrap sample pools tablets in O(tablets).
  struct Sums {
    double n = 0, s = 0, q = 0;
    void add(double x) { n += 1, s += x, q += x * x; }
    void add(const Sums& o) { n += o.n, s += o.s, q += o.q; }
  };
  std::vector<Sums> reward(tablets), cycle(tablets);
  for (size_t k = 0; k < passes.size(); ++k) {
    const Pass& p = passes[k];
    if (!p.complete) continue;
    reward[p.tablet].add(use_mass ? p.mass : p.residence());
    if (k + 1 < passes.size() && passes[k + 1].tablet == p.tablet)
      cycle[p.tablet].add(passes[k + 1].enter - p.enter);
  }
  auto predict = [&](const Sums& r, const Sums& c) {
    if (r.n < 2 || c.n < 2) return kNaN;
    const double mr = r.s / r.n, mc = c.s / c.n;
    const double vr = std::max(0.0, (r.q - r.n * mr * mr) / (r.n - 1)),
                 vc = std::max(0.0, (c.q - c.n * mc * mc) / (c.n - 1));
    return renewal_cov(mc, std::sqrt(vc), mr, std::sqrt(vr), t);
  };
  Sums r_all, c_all;
  for (int i = 0; i < tablets; ++i) r_all.add(reward[i]), c_all.add(cycle[i]);
  Estimate e;
  e.value = predict(r_all, c_all);
  std::vector<double> boot;
  for (int b = 0; b < resamples && tablets > 1; ++b) {
    Sums r, c;
    for (int k = 0; k < tablets; ++k) {
      const int i = draw(seed, b, k, tablets);
      r.add(reward[i]);
      c.add(cycle[i]);
    }
    boot.push_back(predict(r, c));
  }
  percentiles(boot, e.lo, e.hi);
  return e;
}

}  // namespace vibrocoat::coating
