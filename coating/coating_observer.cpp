#include "coating/coating_observer.hpp"

#include <chrono>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "coating/renewal.hpp"
#include "dem_lite/binary_io.hpp"
#include "dem_lite/neighbor_list.hpp"

namespace vibrocoat::coating {

namespace bin = dem::bin;

void to_drum_frame(const dem::DrumState& drum, int n, const double* x, const double* y,
                   const double* z, const double* qw, const double* qx, const double* qy,
                   const double* qz, Shape shape, double radius,
                   const dem::BiconvexGeometry& geometry, double length, DrumFrameBed& bed) {
  bed.x.resize(n);
  bed.y.resize(n);
  bed.z.resize(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 d = drum.to_drum({x[i], y[i], z[i]});
    bed.x[i] = d.x;
    bed.y[i] = d.y;
    bed.z[i] = d.z;
  }
  BedView& v = bed.view;
  v = BedView{};
  v.n = n;
  v.x = bed.x.data();
  v.y = bed.y.data();
  v.z = bed.z.data();
  v.shape = shape;
  v.radius = radius;
  v.biconvex = geometry;
  v.length = length;
  if (shape == Shape::Biconvex) {
    // The drum frame is the inertial one turned by theta about z: q_drum = rot_z(-theta) q.
    const Quat r = dem::axis_angle({0, 0, 1}, -drum.theta);
    for (auto* a : {&bed.qw, &bed.qx, &bed.qy, &bed.qz}) a->resize(n);
    for (int i = 0; i < n; ++i) {
      const Quat q = r * Quat{qw[i], qx[i], qy[i], qz[i]};
      bed.qw[i] = q.w;
      bed.qx[i] = q.x;
      bed.qy[i] = q.y;
      bed.qz[i] = q.z;
    }
    v.qw = bed.qw.data();
    v.qx = bed.qx.data();
    v.qy = bed.qy.data();
    v.qz = bed.qz.data();
  }
}

CoatingObserver::CoatingObserver(const SprayConfig& spray, const dem::World& world)
    : spray_(spray), world_(&world) {
  const dem::DemConfig& cfg = world.config();
  R_ = cfg.R;
  length_ = cfg.length;
  dt_ = cfg.dt;
  n_ = world.size() > 0 ? world.size() : cfg.particles;
  every_ = std::max<std::int64_t>(1, std::llround(spray.interval / cfg.dt));
  interval_ = static_cast<double>(every_) * cfg.dt;
  s0_ = world.settle_steps() + std::llround(spray.start / cfg.dt);
  nozzle_ = spray.nozzle;
  if (nozzle_.z < 0) nozzle_.z = 0.5 * length_;
  axis_ = (1.0 / norm(spray.direction)) * spray.direction;
  mass_.assign(n_, 0);
  cap_.assign(n_, 0);
  band_.assign(n_, 0);
  exposure_.assign(n_, 0);
  received_.assign(n_, 0);
  exposed_.assign(n_, 0);
  tracker_ = PassTracker(n_, interval_, spray.gap);
}

std::int64_t CoatingObserver::steps_to_next_sample(std::int64_t step) const {
  const std::int64_t s = step - s0_;
  if (s < every_) return every_ - s;
  return every_ - s % every_;
}

void CoatingObserver::observe(const dem::World& world) {
  const std::int64_t s = world.step_count() - s0_;
  if (s < every_ || s % every_ != 0) return;
  const dem::ParticleArrays& p = world.particles();
  const dem::DemConfig& cfg = world.config();
  if (cfg.shape == dem::TabletShape::Biconvex)
    to_drum_frame(world.drum(), world.size(), p.x.data(), p.y.data(), p.z.data(), p.qw.data(),
                  p.qx.data(), p.qy.data(), p.qz.data(), Shape::Biconvex, world.radius(),
                  cfg.tablet, length_, bed_);
  else
    to_drum_frame(world.drum(), world.size(), p.x.data(), p.y.data(), p.z.data(), nullptr,
                  nullptr, nullptr, nullptr, Shape::Sphere, world.radius(), cfg.tablet, length_,
                  bed_);
  evaluate(bed_.view, static_cast<double>(s) * dt_);
}

void CoatingObserver::evaluate(const BedView& bed, double t) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fill(received_.begin(), received_.end(), 0.0);
  std::fill(exposed_.begin(), exposed_.end(), 0);
  const double total = spray_.rate * interval_;
  const double half = 0.5 * spray_.cone_angle * std::numbers::pi / 180.0;
  if (spray_.method == SprayMethod::Rays) {
    const double rb = bed.bounding_radius();
    const RayGrid grid(bed, -rb, 2 * R_ + rb, -R_ - rb, R_ + rb);
    const double dm = total / spray_.rays;
    for (int k = 0; k < spray_.rays; ++k) {
      const Vec3 u = cone_ray(axis_, half, spray_.seed, evaluations_, k);
      const FirstHit h = grid.first_hit(nozzle_, u, distance_to_drum_wall(nozzle_, u, R_));
      if (h.index < 0) {
        missed_ += dm;
        continue;
      }
      deposited_ += dm;
      received_[h.index] += dm;
      exposed_[h.index] = 1;
      if (h.surface == Surface::Cap) cap_[h.index] += dm;
      if (h.surface == Surface::Band) band_[h.index] += dm;
    }
  } else {
    const double cos_half = std::cos(half);
    int inside = 0;
    for (int i = 0; i < bed.n; ++i) {
      Vec3 d{bed.x[i] - nozzle_.x, bed.y[i] - nozzle_.y, bed.z[i] - nozzle_.z};
      if (bed.length > 0) d.z = dem::periodic_delta(d.z, bed.length);
      if (bed.y[i] >= spray_.zone_bottom && dot(d, axis_) >= norm(d) * cos_half) {
        exposed_[i] = 1;
        ++inside;
      }
    }
    if (inside == 0) missed_ += total;
    for (int i = 0; i < bed.n && inside > 0; ++i)
      if (exposed_[i]) {
        received_[i] = total / inside;
        deposited_ += received_[i];
      }
  }
  sprayed_ += total;
  for (int i = 0; i < n_; ++i) {
    mass_[i] += received_[i];
    if (exposed_[i]) exposure_[i] += interval_;
  }
  ++evaluations_;
  tracker_.record(t, exposed_, received_);
  if (evaluations_ % cov_stride_ == 0) cov_series_.push_back({t, cov(mass_)});
  if (static_cast<std::int64_t>(cov_series_.size()) == kCovSeriesPoints) {
    // Every other kept point (those at multiples of twice the stride) stays: bounded memory.
    for (size_t k = 0; 2 * k + 1 < cov_series_.size(); ++k) cov_series_[k] = cov_series_[2 * k + 1];
    cov_series_.resize(cov_series_.size() / 2);
    cov_stride_ *= 2;
  }
  cast_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void CoatingObserver::save(std::string& out) const {
  bin::put(out, evaluations_);
  bin::put(out, sprayed_);
  bin::put(out, deposited_);
  bin::put(out, missed_);
  bin::put_vec(out, mass_);
  bin::put_vec(out, cap_);
  bin::put_vec(out, band_);
  bin::put_vec(out, exposure_);
  tracker_.save(out);
  bin::put(out, cov_stride_);
  bin::put_vec(out, cov_series_);
}

void CoatingObserver::load(const std::string& in, size_t& pos, std::int64_t step) {
  // One evaluation every every_ steps from s0_ + every_ on, up to the restored world's step.
  const std::int64_t max_evaluations = std::max<std::int64_t>(0, (step - s0_) / every_);
  const auto count = static_cast<size_t>(n_);
  const auto evaluations = bin::in_range(bin::get<std::int64_t>(in, pos), 0, max_evaluations,
                                         "the spray evaluation count");
  std::array<double, 3> totals{};
  for (double& v : totals) {
    v = bin::finite(bin::get<double>(in, pos), "a sprayed-mass total");
    if (v < 0) bin::inconsistent("a sprayed-mass total is negative");
  }
  std::array<std::vector<double>, 4> per_tablet;
  for (auto& v : per_tablet) {
    v = bin::get_vec_n<double>(in, pos, count, "a per-tablet coating field");
    for (double x : v) bin::finite(x, "a per-tablet coating figure");
  }
  PassTracker tracker;
  tracker.load(in, pos,
               {.tablets = n_, .interval = interval_, .gap = spray_.gap,
                .horizon = static_cast<double>(max_evaluations + 1) * interval_});
  const auto stride = bin::in_range(bin::get<std::int64_t>(in, pos), 1, std::int64_t{1} << 62,
                                    "the CoV series stride");
  auto series = bin::get_vec<CovPoint>(in, pos);
  if (static_cast<std::int64_t>(series.size()) >= kCovSeriesPoints ||
      static_cast<std::int64_t>(series.size()) != evaluations / stride)
    throw std::runtime_error("checkpoint is inconsistent: the CoV series holds " +
                             std::to_string(series.size()) + " points of " +
                             std::to_string(evaluations) + " evaluations");
  for (const CovPoint& c : series)
    for (double v : {c.t, c.cov}) bin::finite(v, "a CoV series point");
  evaluations_ = evaluations;
  sprayed_ = totals[0];
  deposited_ = totals[1];
  missed_ = totals[2];
  mass_ = std::move(per_tablet[0]);
  cap_ = std::move(per_tablet[1]);
  band_ = std::move(per_tablet[2]);
  exposure_ = std::move(per_tablet[3]);
  tracker_ = std::move(tracker);
  cov_stride_ = stride;
  cov_series_ = std::move(series);
}

}  // namespace vibrocoat::coating
