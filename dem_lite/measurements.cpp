#include "dem_lite/measurements.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dem_lite/binary_io.hpp"

namespace vibrocoat::dem {

SampleSchedule SampleSchedule::of(const DemConfig& cfg) {
  SampleSchedule s;
  s.start = std::llround(cfg.settle / cfg.dt) + std::llround(cfg.skip / cfg.dt);
  const std::int64_t lag_steps = std::max<std::int64_t>(1, std::llround(cfg.lag_seconds() / cfg.dt));
  s.sample_every = std::max<std::int64_t>(1, lag_steps / cfg.samples_per_lag);
  s.lag_samples = static_cast<int>(std::max<std::int64_t>(1, std::llround(
      static_cast<double>(lag_steps) / static_cast<double>(s.sample_every))));
  s.centroid_every = std::max<std::int64_t>(
      1, std::llround(cfg.period() / cfg.dt / cfg.centroid_per_period));
  return s;
}

SampleSchedule SampleSchedule::on_frames(const DemConfig& cfg, std::int64_t frame_every) {
  const SampleSchedule d = of(cfg);
  const auto round_up = [&](std::int64_t steps) {
    return frame_every * std::max<std::int64_t>(1, std::llround(static_cast<double>(steps) /
                                                                static_cast<double>(frame_every)));
  };
  SampleSchedule s;
  s.start = (d.start + frame_every - 1) / frame_every * frame_every;
  s.sample_every = round_up(d.sample_every);
  s.centroid_every = round_up(d.centroid_every);
  const double lag_steps = static_cast<double>(d.sample_every) * d.lag_samples;
  s.lag_samples = static_cast<int>(std::max<long long>(
      1, std::llround(lag_steps / static_cast<double>(s.sample_every))));
  return s;
}

bool SampleSchedule::due(std::int64_t step) const {
  const std::int64_t s = step - start;
  return s >= 0 && (s % sample_every == 0 || s % centroid_every == 0);
}

Measurements::Measurements(const DemConfig& cfg, int particles)
    : Measurements(cfg, particles, SampleSchedule::of(cfg)) {}

Measurements::Measurements(const DemConfig& cfg, int particles, const SampleSchedule& schedule)
    : dt_(cfg.dt), R_(cfg.R), near_(cfg.diameter), n_(particles), cycles_(cfg.period()),
      subharmonic_(cfg.period()) {
  skip_steps_ = schedule.start;
  sample_every_ = schedule.sample_every;
  lag_samples_ = schedule.lag_samples;
  lag_ = static_cast<double>(lag_samples_ * sample_every_) * cfg.dt;
  centroid_every_ = schedule.centroid_every;
  phi_.assign(static_cast<size_t>(lag_samples_ + 1) * n_, 0.0);
  near_wall_.assign(phi_.size(), 0);
}

std::int64_t Measurements::steps_to_next_sample(std::int64_t step) const {
  const std::int64_t s = step + 1 - skip_steps_;  // the next step, counted from the first sample
  if (s <= 0) return 1 - s;
  const std::int64_t a = (sample_every_ - s % sample_every_) % sample_every_;
  const std::int64_t b = (centroid_every_ - s % centroid_every_) % centroid_every_;
  return 1 + std::min(a, b);
}

BedFrame bed_frame(const World& world) {
  const ParticleArrays& p = world.particles();
  BedFrame f;
  f.step = world.step_count();
  f.tau = world.vibration_time();
  f.drum = world.drum();
  f.wall = &world.wall();
  f.n = world.size();
  f.x = p.x.data();
  f.y = p.y.data();
  f.z = p.z.data();
  if (world.biconvex()) {
    f.qw = p.qw.data();
    f.qx = p.qx.data();
    f.qy = p.qy.data();
    f.qz = p.qz.data();
  }
  return f;
}

void Measurements::observe(const World& world) {
  const std::int64_t s = world.step_count() - skip_steps_;
  if (s < 0 || (s % sample_every_ != 0 && s % centroid_every_ != 0)) return;
  observe(bed_frame(world));
}

void Measurements::observe(const BedFrame& f) {
  const std::int64_t s = f.step - skip_steps_;
  if (s < 0) return;
  const bool omega_due = s % sample_every_ == 0, centroid_due = s % centroid_every_ == 0;
  if (!omega_due && !centroid_due) return;
  if (f.n != n_)
    throw std::invalid_argument("a frame of " + std::to_string(f.n) + " bodies given to the " +
                                "measurements of " + std::to_string(n_));
  const DrumState& drum = f.drum;
  const BedFrame& p = f;
  const Wall& wall = *f.wall;
  const double tau = f.tau;
  if (centroid_due) {
    double y = 0, yd = 0;
    for (int i = 0; i < n_; ++i) {
      y += p.y[i];
      yd += drum.to_drum({p.x[i], p.y[i], 0}).y;
    }
    add(CentroidSample{tau, y / n_, yd / n_});
    if (f.oriented()) {
      const Vec3 c = drum.centre();
      const double cos_face = std::cos(kFaceAngle);
      for (int i = 0; i < n_; ++i) {
        const Vec3 x{p.x[i], p.y[i], p.z[i]};
        if (wall.distance(x, drum) > near_) continue;
        const Vec3 radial{x.x - c.x, x.y - c.y, 0};
        const double rho = norm(radial);
        if (rho == 0) continue;
        ++near_oriented_;
        if (std::fabs(dot(body_z(f.orientation(i)), radial)) >= cos_face * rho) ++on_face_;
      }
    }
  }
  if (!omega_due) return;
  const int slots = lag_samples_ + 1;
  const size_t cur = static_cast<size_t>(taken_ % slots) * n_;
  const size_t prev = static_cast<size_t>((taken_ + slots - 1) % slots) * n_;
  const double pi = std::numbers::pi;
  for (int i = 0; i < n_; ++i) {
    const Vec3 d = drum.to_drum({p.x[i], p.y[i], 0});
    double phi = polar_angle(d, R_);
    if (taken_ > 0) {  // unwrap against the previous sample
      const double before = phi_[prev + i];
      double jump = phi - std::remainder(before, 2.0 * pi);
      jump = std::remainder(jump, 2.0 * pi);
      phi = before + jump;
    }
    phi_[cur + i] = phi;
    near_wall_[cur + i] = wall.distance({p.x[i], p.y[i], p.z[i]}, drum) <= near_ ? 1 : 0;
  }
  if (taken_ >= lag_samples_) {
    const size_t old = static_cast<size_t>((taken_ - lag_samples_) % slots) * n_;
    const double t0 = tau - lag_;
    for (int i = 0; i < n_; ++i)
      if (near_wall_[old + i]) add(OmegaSample{t0, i, (phi_[cur + i] - phi_[old + i]) / lag_});
  }
  ++taken_;
}

void Measurements::add(const OmegaSample& q) {
  omega_moments_.add(q.omega);
  omega_sample_.add(q.omega);
  cycles_.add(q);
  if (sink_) sink_->omega(q);
  else samples_.push_back(q);
}

void Measurements::add(const CentroidSample& c) {
  subharmonic_.add(c);
  if (sink_) sink_->centroid(c);
  else centroid_.push_back(c);
}

void Measurements::stream_to(SeriesSink* sink) {
  sink_ = sink;
  if (!sink_) return;
  for (const auto& q : samples_) sink_->omega(q);
  for (const auto& c : centroid_) sink_->centroid(c);
  samples_ = {};
  centroid_ = {};
}

void Measurements::save(std::string& out) const {
  bin::put(out, taken_);
  bin::put_vec(out, phi_);
  bin::put_vec(out, near_wall_);
  bin::put(out, static_cast<std::uint8_t>(sink_ != nullptr));  // streamed: the sink's state
  if (sink_) {
    sink_->save(out);
  } else {
    bin::put_vec(out, samples_);
    bin::put_vec(out, centroid_);
  }
  bin::put(out, omega_moments_);
  omega_sample_.save(out);
  cycles_.save(out);
  subharmonic_.save(out);
  bin::put(out, near_oriented_);
  bin::put(out, on_face_);
}

void Measurements::load(const std::string& in, size_t& pos, std::int64_t step) {
  // The restored world's step bounds every count: at most one omega and one centroid sample
  // per step, times within the steps run (plus the lag).
  const std::int64_t due = std::max<std::int64_t>(0, step + 1 - skip_steps_);
  const std::int64_t max_taken = (due + sample_every_ - 1) / sample_every_;
  const std::int64_t max_centroid = (due + centroid_every_ - 1) / centroid_every_;
  const RestoreBounds at{.samples = max_taken * n_,
                         .horizon = 2.0 * static_cast<double>(step + 1) * dt_ + lag_};
  const auto taken = bin::in_range(bin::get<std::int64_t>(in, pos), 0, max_taken,
                                   "the omega_circ sampling count");
  auto phi = bin::get_vec_n<double>(in, pos, phi_.size(), "the polar-angle ring");
  auto near = bin::get_vec_n<std::uint8_t>(in, pos, near_wall_.size(), "the near-wall ring");
  for (double v : phi) bin::finite(v, "a polar angle");
  for (std::uint8_t v : near)
    if (v > 1) bin::inconsistent("a near-wall flag is " + std::to_string(v) + ", not 0 or 1");
  const bool streamed = bin::get_flag<std::uint8_t>(in, pos, "the streamed-series");
  if (streamed && !sink_)
    throw std::runtime_error("checkpoint streamed its series to files (omega_samples.csv, "
                             "centroid.csv); this run keeps them in memory");
  std::vector<OmegaSample> samples;
  std::vector<CentroidSample> centroid;
  if (streamed) {
    sink_->load(in, pos);
  } else {
    samples = bin::get_vec<OmegaSample>(in, pos);
    centroid = bin::get_vec<CentroidSample>(in, pos);
    for (const OmegaSample& q : samples) {
      bin::in_range(q.particle, 0, n_ - 1, "an omega_circ sample's particle");
      if (!(std::fabs(bin::finite(q.t, "an omega_circ sample's time")) <= at.horizon))
        bin::inconsistent("an omega_circ sample at t = " + std::to_string(q.t) +
                          " s lies after the run");
      bin::finite(q.omega, "an omega_circ sample");
    }
    for (const CentroidSample& c : centroid)
      for (double v : {c.t, c.y, c.y_drum}) bin::finite(v, "a centroid sample");
    bin::in_range(static_cast<std::int64_t>(centroid.size()), 0, max_centroid,
                  "the centroid sample count");
  }
  const auto moments = bin::get<RunningMoments>(in, pos);
  moments.check_restored(at.samples, "the omega_circ statistics");
  if (!streamed && static_cast<std::int64_t>(samples.size()) != moments.n)
    bin::inconsistent("the omega_circ statistics count " + std::to_string(moments.n) +
                      " samples, the series holds " + std::to_string(samples.size()));
  omega_sample_.load(in, pos);
  if (omega_sample_.seen() != moments.n)
    bin::inconsistent("the omega_circ statistics count " + std::to_string(moments.n) +
                      " samples, the bimodality sample " + std::to_string(omega_sample_.seen()));
  cycles_.load(in, pos, {.samples = moments.n, .horizon = at.horizon});
  subharmonic_.load(in, pos, {.samples = max_centroid, .horizon = at.horizon});
  const auto near_oriented = bin::in_range(bin::get<std::int64_t>(in, pos), 0,
                                           max_centroid * n_, "the near-wall orientation count");
  on_face_ = bin::in_range(bin::get<std::int64_t>(in, pos), 0, near_oriented, "the on-face count");
  near_oriented_ = near_oriented;
  taken_ = taken;
  phi_ = std::move(phi);
  near_wall_ = std::move(near);
  samples_ = std::move(samples);
  centroid_ = std::move(centroid);
  omega_moments_ = moments;
  loaded_streamed_ = streamed;
}

void Measurements::commit_load() {
  if (!sink_) return;
  if (loaded_streamed_) sink_->commit_load();
  else stream_to(sink_);  // a run that kept them in memory continues streamed
}

Period2Verdict period2_verdict(const Subharmonic& s) {
  Period2Verdict v;
  v.decided = s.periods >= kMinPeriod2Periods;
  const double noise = s.periods > 0 ? 2.0 / std::sqrt(static_cast<double>(s.periods)) : 1e300;
  v.doubled = v.decided && s.ratio > 0.5 && s.strobe_alternation > std::max(0.6, noise);
  return v;
}

BedPacking bed_packing(const World& world) { return bed_packing(world.config(), bed_frame(world)); }

BedPacking bed_packing(const DemConfig& cfg, const BedFrame& p) {
  const BiconvexGeometry& g = cfg.tablet;
  const double w = cfg.contact_diameter(), R = cfg.R;
  const int columns = std::max(1, static_cast<int>(R / w));  // over |x - R| < R / 2
  std::vector<double> top(columns, -1e300);
  const bool biconvex = cfg.shape == TabletShape::Biconvex;
  for (int i = 0; i < p.n; ++i) {
    const double u = p.x[i] - (R - 0.5 * R);
    if (u < 0 || u >= R) continue;
    double up = cfg.radius();
    if (biconvex) {  // support height of the tablet in +y (biconvex_geometry.hpp)
      const double c = p.oriented() ? std::fabs(body_z(p.orientation(i)).y) : 1.0;
      const double rb = g.band_radius(), rc = g.cap_radius();
      const double cos_alpha = std::sqrt(1.0 - (rb / rc) * (rb / rc));
      up = c >= cos_alpha ? rc - g.cap_centre_offset() * c
                          : rb * std::sqrt(1.0 - c * c) + g.band_half_thickness() * c;
    }
    const int k = std::min(columns - 1, static_cast<int>(u / R * columns));
    top[k] = std::max(top[k], p.y[i] + up);
  }
  double sum = 0;
  int used = 0;
  for (double t : top)
    if (t > -1e300) sum += t, ++used;
  BedPacking b;
  if (used == 0) return b;
  const double pi = std::numbers::pi;
  const double h = std::clamp(sum / used, -R, R);  // relative to the drum centre (y = 0)
  const double above = R * R * std::acos(h / R) - h * std::sqrt(R * R - h * h);
  b.measured = true;
  b.surface_height = h;
  b.fill_fraction = 1.0 - above / (pi * R * R);
  const double volume = biconvex ? g.volume() : pi * std::pow(cfg.diameter, 3) / 6.0;
  b.solid_fraction = p.n * volume / (pi * R * R * cfg.length);
  b.bed_packing = b.solid_fraction / b.fill_fraction;
  return b;
}

Moments moments(const std::vector<double>& v) {
  Moments m;
  m.n = static_cast<long>(v.size());
  if (m.n == 0) return m;
  double s = 0;
  for (double x : v) s += x;
  m.mean = s / m.n;
  double m2 = 0, m3 = 0, m4 = 0;
  for (double x : v) {
    const double d = x - m.mean, d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  m2 /= m.n;
  m3 /= m.n;
  m4 /= m.n;
  m.std = m.n > 1 ? std::sqrt(m2 * m.n / (m.n - 1)) : 0.0;
  if (m2 > 0) {
    m.skewness = m3 / std::pow(m2, 1.5);
    m.excess_kurtosis = m4 / (m2 * m2) - 3.0;
  }
  return m;
}

double sarle_coefficient(const std::vector<double>& v) { return sarle_coefficient(moments(v)); }

double sarle_coefficient(const Moments& m) {
  const double n = static_cast<double>(m.n);
  if (n < 4) return 0;
  // Bias-corrected sample skewness and excess kurtosis (as in SAS / Pfister et al. 2013).
  const double g = m.skewness * std::sqrt(n * (n - 1)) / (n - 2);
  const double k = ((n + 1) * m.excess_kurtosis + 6) * (n - 1) / ((n - 2) * (n - 3));
  return (g * g + 1) / (k + 3 * (n - 1) * (n - 1) / ((n - 2) * (n - 3)));
}

MixtureFit fit_two_gaussians(const std::vector<double>& v) {
  MixtureFit f;
  const Moments m = moments(v);
  const double n = static_cast<double>(v.size());
  const double log2pi = std::log(2.0 * std::numbers::pi);
  if (v.size() < 5 || m.std == 0) return f;
  double ll1 = 0;
  const double var = m.std * m.std;
  for (double x : v) ll1 += -0.5 * (log2pi + std::log(var) + (x - m.mean) * (x - m.mean) / var);
  f.bic1 = -2 * ll1 + 2 * std::log(n);
  // EM from a deterministic start: the halves below and above the median.
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const size_t half = sorted.size() / 2;
  auto part = [&](size_t a, size_t b, double& mu, double& sd) {
    double s = 0, s2 = 0;
    for (size_t i = a; i < b; ++i) s += sorted[i];
    mu = s / (b - a);
    for (size_t i = a; i < b; ++i) s2 += (sorted[i] - mu) * (sorted[i] - mu);
    sd = std::sqrt(std::max(s2 / (b - a), 1e-6 * var));
  };
  double w = 0.5, mu1, s1, mu2, s2;
  part(0, half, mu1, s1);
  part(half, sorted.size(), mu2, s2);
  double ll2 = -1e300;
  std::vector<double> resp(v.size());
  for (int it = 0; it < 500; ++it) {
    double ll = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      const double a = w * std::exp(-0.5 * (v[i] - mu1) * (v[i] - mu1) / (s1 * s1)) / s1;
      const double b = (1 - w) * std::exp(-0.5 * (v[i] - mu2) * (v[i] - mu2) / (s2 * s2)) / s2;
      const double tot = std::max(a + b, 1e-300);
      resp[i] = a / tot;
      ll += std::log(tot) - 0.5 * log2pi;
    }
    double r1 = 0, x1 = 0, x2 = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      r1 += resp[i];
      x1 += resp[i] * v[i];
      x2 += (1 - resp[i]) * v[i];
    }
    const double r2 = n - r1;
    if (r1 < 1 || r2 < 1) break;
    mu1 = x1 / r1;
    mu2 = x2 / r2;
    double q1 = 0, q2 = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      q1 += resp[i] * (v[i] - mu1) * (v[i] - mu1);
      q2 += (1 - resp[i]) * (v[i] - mu2) * (v[i] - mu2);
    }
    s1 = std::sqrt(std::max(q1 / r1, 1e-6 * var));
    s2 = std::sqrt(std::max(q2 / r2, 1e-6 * var));
    w = r1 / n;
    const bool converged = std::fabs(ll - ll2) < 1e-9 * std::fabs(ll);
    ll2 = ll;
    if (converged) break;
  }
  f.weight1 = w;
  f.mean1 = mu1;
  f.std1 = s1;
  f.mean2 = mu2;
  f.std2 = s2;
  f.bic2 = -2 * ll2 + 5 * std::log(n);
  f.ashman_d = std::sqrt(2.0) * std::fabs(mu1 - mu2) / std::sqrt(s1 * s1 + s2 * s2);
  return f;
}

Bimodality bimodality(const std::vector<double>& v) {
  Bimodality b;
  b.statistic = "ashman_d_of_bic_preferred_2_gaussian_mixture";
  b.sarle = sarle_coefficient(v);
  b.fit = fit_two_gaussians(v);
  const bool two = b.fit.bic1 - b.fit.bic2 > 10.0;
  const double wmin = std::min(b.fit.weight1, 1 - b.fit.weight1);
  b.value = two ? b.fit.ashman_d : 0.0;
  b.bimodal = two && b.fit.ashman_d > 2.0 && wmin > 0.05;
  return b;
}

Subharmonic subharmonic(const std::vector<CentroidSample>& c, double period) {
  Subharmonic s;
  if (c.size() < 8) return s;
  const double t0 = c.front().t;
  const long pairs = static_cast<long>((c.back().t - t0) / (2 * period));
  s.periods = 2 * pairs;
  if (pairs < 1) return s;
  const double t_stop = t0 + 2 * pairs * period - 1e-12;
  size_t n = 0;
  double mean = 0, mean_d = 0;
  for (const auto& q : c) {
    if (q.t > t_stop) break;
    mean += q.y;
    mean_d += q.y_drum;
    ++n;
  }
  mean /= n;
  mean_d /= n;
  const double w = 2 * std::numbers::pi / period;
  std::complex<double> half{}, full{}, half_d{}, full_d{};
  for (size_t k = 0; k < n; ++k) {
    const double t = c[k].t - t0;
    const std::complex<double> eh = std::polar(1.0, -0.5 * w * t), ef = std::polar(1.0, -w * t);
    half += (c[k].y - mean) * eh;
    full += (c[k].y - mean) * ef;
    half_d += (c[k].y_drum - mean_d) * eh;
    full_d += (c[k].y_drum - mean_d) * ef;
  }
  s.amp_half = 2.0 * std::abs(half) / n;
  s.amp_full = 2.0 * std::abs(full) / n;
  s.ratio = s.amp_full > 0 ? s.amp_half / s.amp_full : 0;
  s.ratio_drum_frame = std::abs(full_d) > 0 ? std::abs(half_d) / std::abs(full_d) : 0;
  // Stroboscopic: the sample nearest each period start.
  std::vector<double> strobe;
  size_t k = 0;
  for (long m = 0; m < s.periods; ++m) {
    const double target = t0 + m * period;
    while (k + 1 < n && std::fabs(c[k + 1].t - target) < std::fabs(c[k].t - target)) ++k;
    strobe.push_back(c[k].y);
  }
  const Moments ms = moments(strobe);
  double alt = 0;
  for (size_t m = 0; m < strobe.size(); ++m) alt += (m % 2 ? -1.0 : 1.0) * (strobe[m] - ms.mean);
  alt /= strobe.size();
  const double pop_std = ms.std * std::sqrt((ms.n - 1.0) / ms.n);  // population std
  s.strobe_alternation = pop_std > 0 ? std::fabs(alt) / pop_std : 0;
  return s;
}

}  // namespace vibrocoat::dem

namespace vibrocoat::dem {

CycleAlternation cycle_alternation(const std::vector<OmegaSample>& samples, double period) {
  CycleAlternation a;
  if (samples.empty()) return a;
  double t0 = samples.front().t;
  for (const auto& q : samples) t0 = std::min(t0, q.t);
  std::vector<double> sum, count;
  double even = 0, odd = 0;
  long n_even = 0, n_odd = 0;
  for (const auto& q : samples) {
    const auto k = static_cast<size_t>(std::floor((q.t - t0) / period + 1e-9));
    if (k >= sum.size()) {
      sum.resize(k + 1, 0.0);
      count.resize(k + 1, 0.0);
    }
    sum[k] += q.omega;
    count[k] += 1;
    (k % 2 ? odd : even) += q.omega;
    ++(k % 2 ? n_odd : n_even);
  }
  a.even_mean = n_even ? even / n_even : 0;
  a.odd_mean = n_odd ? odd / n_odd : 0;
  std::vector<double> means;
  std::vector<int> parity;
  for (size_t k = 0; k < sum.size(); ++k)
    if (count[k] > 0) {
      means.push_back(sum[k] / count[k]);
      parity.push_back(k % 2 ? -1 : 1);
    }
  a.cycles = static_cast<long>(means.size());
  const Moments m = moments(means);
  if (m.n < 2) return a;
  double alt = 0;
  for (size_t k = 0; k < means.size(); ++k) alt += parity[k] * (means[k] - m.mean);
  alt /= static_cast<double>(means.size());
  const double pop_std = m.std * std::sqrt((m.n - 1.0) / m.n);
  a.alternation = pop_std > 0 ? std::fabs(alt) / pop_std : 0;
  return a;
}

}  // namespace vibrocoat::dem
