#include "dem_lite/series_statistics.hpp"

#include <cmath>
#include <algorithm>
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

void RunningMoments::check_restored(std::int64_t max_n, const char* what) const {
  bin::in_range(n, 0, max_n, what);
  for (double v : {mean, m2, m3, m4}) bin::finite(v, what);
  if (m2 < 0 || m4 < 0) bin::inconsistent(std::string(what) + " has a negative even moment");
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
  if (seen_ < 0)
    bin::inconsistent("the bimodality sample has seen " + std::to_string(seen_) + " values");
  values_ = bin::get_vec_n<double>(in, pos, static_cast<size_t>(std::min(seen_, capacity_)),
                                   "the bimodality sample");
  for (double v : values_) bin::finite(v, "a bimodality sample value");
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

void CycleStatistics::load(const std::string& in, size_t& pos, const RestoreBounds& b) {
  const double period = s_.period;
  const State s = bin::get<State>(in, pos);
  if (s.period != period)
    bin::inconsistent("cycle statistics of another period (" + std::to_string(s.period) + " s)");
  // Every sample lands in one cycle of one parity; the cycle index follows from its time.
  const auto cycles = static_cast<std::int64_t>(b.horizon / period) + 2;
  if (s.started != (b.samples > 0 ? 1 : 0) || s.n_even < 0 || s.n_odd < 0 ||
      s.n_even > b.samples || s.n_odd != b.samples - s.n_even)
    bin::inconsistent("the cycle statistics count " + std::to_string(s.n_even) + " + " +
                      std::to_string(s.n_odd) + " samples of " + std::to_string(b.samples));
  bin::in_range(s.cycle, -1, cycles, "the current cycle");
  bin::in_range(s.count, 0, b.samples, "the current cycle's sample count");
  if (!(std::fabs(bin::finite(s.t0, "the cycles' start")) <= b.horizon))
    bin::inconsistent("the cycles start at " + std::to_string(s.t0) + " s, after the run");
  for (double v : {s.sum, s.even, s.odd, s.parity_mean}) bin::finite(v, "a cycle sum");
  s.means.check_restored(b.samples, "the cycle means");
  bin::in_range(s.parity, -s.means.n, s.means.n, "the cycle parity sum");
  s_ = s;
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

namespace {
bool finite(const std::complex<double>& z) { return std::isfinite(z.real()) && std::isfinite(z.imag()); }
}  // namespace

void SubharmonicStatistics::Sums::check_restored(std::int64_t max_n, std::int64_t max_block) const {
  bin::in_range(block, 0, max_block, "a subharmonic block");
  bin::in_range(n, 0, max_n, "a subharmonic block's sample count");
  bin::finite(y, "a subharmonic sum");
  bin::finite(y_drum, "a subharmonic sum");
  for (const auto& z : {y_half, y_full, d_half, d_full, half, full})
    if (!finite(z)) bin::inconsistent("a subharmonic DFT sum is not finite");
}

void SubharmonicStatistics::load(const std::string& in, size_t& pos, const RestoreBounds& b) {
  const double period = s_.period;
  const State s = bin::get<State>(in, pos);
  if (s.period != period)
    bin::inconsistent("subharmonic statistics of another period (" + std::to_string(s.period) +
                      " s)");
  // Periods and pairs of periods follow from the sample times (within the horizon).
  const auto periods = static_cast<std::int64_t>(b.horizon / period) + 2;
  bin::in_range(s.count, 0, b.samples, "the centroid sample count");
  for (double t : {s.t0, s.t_last, s.pick.t})
    if (!(std::fabs(bin::finite(t, "a centroid time")) <= b.horizon))
      bin::inconsistent("a centroid time " + std::to_string(t) + " s lies after the run");
  for (double y : {s.y0, s.yd0, s.pick.y, s.pick.y_drum, s.strobe_alternating})
    bin::finite(y, "a centroid height");
  bin::in_range(s.pairs, 0, s.count == 0 ? 0 : periods / 2, "the completed pairs of periods");
  bin::in_range(s.target, 0, s.count == 0 ? 0 : periods, "the strobe's period");
  s.done.check_restored(s.count, 0);
  s.strobe.check_restored(2 * s.pairs, "the strobe heights");
  // The strobe heights of periods below 2 pairs are folded in as their pairs complete, so the
  // folded count is min(target, 2 pairs) and the open ones are the periods from there to target.
  if (s.strobe.n != std::min(s.target, 2 * s.pairs))
    bin::inconsistent("the strobe folds " + std::to_string(s.strobe.n) + " periods, not " +
                      std::to_string(std::min(s.target, 2 * s.pairs)));
  auto open = bin::get_vec<Sums>(in, pos);
  if (open.size() > 4)
    bin::inconsistent(std::to_string(open.size()) + " open subharmonic blocks (at most 4)");
  std::int64_t after = s.pairs;
  for (const Sums& o : open) {  // the blocks not yet completed, in increasing order
    o.check_restored(s.count, periods);
    if (o.block < after) bin::inconsistent("subharmonic blocks out of order");
    after = o.block + 1;
  }
  auto strobes = bin::get_vec_n<Strobe>(in, pos, static_cast<size_t>(s.target - s.strobe.n),
                                        "the open strobe heights");
  for (size_t k = 0; k < strobes.size(); ++k) {
    if (strobes[k].m != s.strobe.n + static_cast<std::int64_t>(k))
      bin::inconsistent("strobe heights out of order");
    bin::finite(strobes[k].y, "a strobe height");
  }
  s_ = s;
  open_ = std::move(open);
  strobes_ = std::move(strobes);
}

}  // namespace vibrocoat::dem
