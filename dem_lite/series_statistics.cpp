#include "dem_lite/series_statistics.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dem_lite/binary_io.hpp"

namespace vibrocoat::dem {

void RunningMoments::add(double x) {
  const double n0 = static_cast<double>(n);
  ++n;
  const double nn = static_cast<double>(n);
  const double delta = x - mean, dn = delta / nn, dn2 = dn * dn, term = delta * dn * n0;
  mean += dn;
  m4 += term * dn2 * (nn * nn - 3 * nn + 3) + 6 * dn2 * m2 - 4 * dn * m3;
  m3 += term * dn * (nn - 2) - 3 * dn * m2;
  m2 += term;
}

Moments RunningMoments::moments() const {
  Moments m;
  m.n = n;
  if (n == 0) return m;
  m.mean = mean;
  m.std = n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0;
  const double v = m2 / static_cast<double>(n);
  if (v > 0) {
    m.skewness = m3 / static_cast<double>(n) / std::pow(v, 1.5);
    m.excess_kurtosis = m4 / static_cast<double>(n) / (v * v) - 3.0;
  }
  return m;
}

double RunningMoments::population_std() const {
  return n > 0 ? std::sqrt(m2 / static_cast<double>(n)) : 0.0;
}

void SampleReservoir::add(double x) {
  ++seen_;
  if (static_cast<std::int64_t>(values_.size()) < capacity_) {
    values_.push_back(x);
    return;
  }
  std::uint64_t z = (rng_ += 0x9e3779b97f4a7c15ull);  // SplitMix64
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  const auto j = static_cast<std::int64_t>(z % static_cast<std::uint64_t>(seen_));
  if (j < capacity_) values_[j] = x;  // keeps each value seen with probability capacity / seen
}

void SampleReservoir::save(std::string& out) const {
  bin::put(out, seen_);
  bin::put(out, rng_);
  bin::put_vec(out, values_);
}

void SampleReservoir::load(const std::string& in, size_t& pos) {
  seen_ = bin::get<std::int64_t>(in, pos);
  rng_ = bin::get<std::uint64_t>(in, pos);
  values_ = bin::get_vec<double>(in, pos);
  if (seen_ < 0 || static_cast<std::int64_t>(values_.size()) != std::min(seen_, capacity_))
    throw std::runtime_error("checkpoint is inconsistent: the bimodality sample holds " +
                             std::to_string(values_.size()) + " of " + std::to_string(seen_) +
                             " values (capacity " + std::to_string(capacity_) + ")");
}

void CycleStatistics::fold(State& s) {
  if (s.count == 0) return;
  const double m = s.sum / static_cast<double>(s.count);
  const int sign = s.cycle % 2 ? -1 : 1;
  s.means.add(m);
  s.parity_mean += sign * m;
  s.parity += sign;
  s.sum = 0;
  s.count = 0;
}

void CycleStatistics::add(const OmegaSample& q) {
  if (!s_.started) {
    s_.started = 1;
    s_.t0 = q.t;
  }
  const auto k = static_cast<std::int64_t>(std::floor((q.t - s_.t0) / s_.period + 1e-9));
  if (k != s_.cycle) {
    fold(s_);
    s_.cycle = k;
  }
  s_.sum += q.omega;
  ++s_.count;
  (k % 2 ? s_.odd : s_.even) += q.omega;
  ++(k % 2 ? s_.n_odd : s_.n_even);
}

CycleAlternation CycleStatistics::result() const {
  CycleAlternation a;
  if (!s_.started) return a;
  State s = s_;
  fold(s);
  a.even_mean = s.n_even ? s.even / static_cast<double>(s.n_even) : 0;
  a.odd_mean = s.n_odd ? s.odd / static_cast<double>(s.n_odd) : 0;
  a.cycles = s.means.n;
  if (s.means.n < 2) return a;
  const double n = static_cast<double>(s.means.n);
  const double alt = (s.parity_mean - s.means.mean * static_cast<double>(s.parity)) / n;
  const double pop_std = s.means.population_std();
  a.alternation = pop_std > 0 ? std::fabs(alt) / pop_std : 0;
  return a;
}

void CycleStatistics::save(std::string& out) const { bin::put(out, s_); }

void CycleStatistics::load(const std::string& in, size_t& pos) {
  const double period = s_.period;
  s_ = bin::get<State>(in, pos);
  if (s_.period != period || s_.count < 0 || s_.means.n < 0)
    throw std::runtime_error("checkpoint is inconsistent: cycle statistics of another period");
}

void SubharmonicStatistics::Sums::add(const Sums& o) {
  n += o.n;
  y += o.y;
  y_drum += o.y_drum;
  y_half += o.y_half;
  y_full += o.y_full;
  d_half += o.d_half;
  d_full += o.d_full;
  half += o.half;
  full += o.full;
}

double SubharmonicStatistics::boundary(std::int64_t pair) const {
  return s_.t0 + 2 * pair * s_.period - 1e-12;
}

void SubharmonicStatistics::complete_pairs(std::int64_t pairs) {
  s_.pairs = pairs;
  size_t b = 0;
  for (; b < open_.size() && open_[b].block < pairs; ++b) s_.done.add(open_[b]);
  open_.erase(open_.begin(), open_.begin() + static_cast<std::ptrdiff_t>(b));
  size_t k = 0;
  for (; k < strobes_.size() && strobes_[k].m < 2 * pairs; ++k) {
    s_.strobe.add(strobes_[k].y - s_.y0);
    s_.strobe_alternating += (strobes_[k].m % 2 ? -1.0 : 1.0) * (strobes_[k].y - s_.y0);
  }
  strobes_.erase(strobes_.begin(), strobes_.begin() + static_cast<std::ptrdiff_t>(k));
}

void SubharmonicStatistics::add(const CentroidSample& c) {
  if (s_.count == 0) {
    s_.t0 = c.t;
    s_.y0 = c.y;
    s_.yd0 = c.y_drum;
    s_.pick = c;
  } else {
    // The strobe: the sample nearest each period start, first of equals (subharmonic()'s walk).
    for (double at = s_.t0 + s_.target * s_.period;
         at <= c.t && !(std::fabs(c.t - at) < std::fabs(s_.pick.t - at));
         at = s_.t0 + s_.target * s_.period) {
      strobes_.push_back({s_.target, s_.pick.y});
      ++s_.target;
    }
    s_.pick = c;
  }
  ++s_.count;
  s_.t_last = c.t;
  // The pair of periods this sample belongs to: boundary(b) < t <= boundary(b + 1).
  std::int64_t b = std::max<std::int64_t>(
      0, static_cast<std::int64_t>(std::floor((c.t - s_.t0) / (2 * s_.period))) - 1);
  while (c.t > boundary(b + 1)) ++b;
  if (open_.empty() || open_.back().block != b) open_.push_back({.block = b});
  Sums& s = open_.back();
  const double w = 2 * std::numbers::pi / s_.period, t = c.t - s_.t0;
  const std::complex<double> eh = std::polar(1.0, -0.5 * w * t), ef = std::polar(1.0, -w * t);
  const double y = c.y - s_.y0, yd = c.y_drum - s_.yd0;
  ++s.n;
  s.y += y;
  s.y_drum += yd;
  s.y_half += y * eh;
  s.y_full += y * ef;
  s.d_half += yd * eh;
  s.d_full += yd * ef;
  s.half += eh;
  s.full += ef;
  complete_pairs(static_cast<std::int64_t>((c.t - s_.t0) / (2 * s_.period)));
}

Subharmonic SubharmonicStatistics::result() const {
  Subharmonic r;
  if (s_.count < 8) return r;
  r.periods = 2 * s_.pairs;
  if (s_.pairs < 1) return r;
  const Sums& d = s_.done;
  const double n = static_cast<double>(d.n);
  const double mean = d.y / n, mean_d = d.y_drum / n;  // relative to the first sample's
  const std::complex<double> half = d.y_half - mean * d.half, full = d.y_full - mean * d.full;
  const std::complex<double> half_d = d.d_half - mean_d * d.half;
  const std::complex<double> full_d = d.d_full - mean_d * d.full;
  r.amp_half = 2.0 * std::abs(half) / n;
  r.amp_full = 2.0 * std::abs(full) / n;
  r.ratio = r.amp_full > 0 ? r.amp_half / r.amp_full : 0;
  r.ratio_drum_frame = std::abs(full_d) > 0 ? std::abs(half_d) / std::abs(full_d) : 0;
  // Strobe periods of the completed pairs whose nearest sample is still the latest one (samples
  // sparser than a period) take it, as the walk does at the end of the series.
  RunningMoments strobe = s_.strobe;
  double alternating = s_.strobe_alternating;
  for (std::int64_t m = strobe.n; m < r.periods; ++m) {
    const double y = m < s_.target ? strobes_[m - strobe.n].y : s_.pick.y;
    strobe.add(y - s_.y0);
    alternating += (m % 2 ? -1.0 : 1.0) * (y - s_.y0);
  }
  const double alt = alternating / static_cast<double>(r.periods);  // sum (-1)^m = 0: no mean
  const double pop_std = strobe.population_std();
  r.strobe_alternation = pop_std > 0 ? std::fabs(alt) / pop_std : 0;
  return r;
}

void SubharmonicStatistics::save(std::string& out) const {
  bin::put(out, s_);
  bin::put_vec(out, open_);
  bin::put_vec(out, strobes_);
}

void SubharmonicStatistics::load(const std::string& in, size_t& pos) {
  const double period = s_.period;
  s_ = bin::get<State>(in, pos);
  open_ = bin::get_vec<Sums>(in, pos);
  strobes_ = bin::get_vec<Strobe>(in, pos);
  if (s_.period != period || s_.count < 0 || s_.pairs < 0 ||
      s_.pairs > std::numeric_limits<std::int64_t>::max() / 2 || s_.strobe.n > 2 * s_.pairs ||
      s_.target < 2 * s_.pairs || static_cast<std::int64_t>(strobes_.size()) > s_.target ||
      open_.size() > 4)
    throw std::runtime_error("checkpoint is inconsistent: subharmonic statistics of another "
                             "period or out of order");
}

}  // namespace vibrocoat::dem
