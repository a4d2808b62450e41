#include "dem_lite/wall_impacts.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "dem_lite/binary_io.hpp"
#include "dem_lite/contact_law.hpp"

namespace vibrocoat::dem {

namespace {
// Checkpoints store the records as raw bytes: no padding may carry undefined bytes.
static_assert(sizeof(WallImpact) == 3 * 8 + 15 * 8 + 2 * 4);
constexpr double kTwoContactTimes = 2.0;

/// The part of a perpendicular to n.
inline Vec3 tangential(const Vec3& a, const Vec3& n) { return a - dot(a, n) * n; }
/// A unit vector perpendicular to the unit n.
inline Vec3 any_tangent(const Vec3& n) {
  const Vec3 e = std::fabs(n.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
  const Vec3 t = cross(e, n);
  return (1.0 / norm(t)) * t;
}
}  // namespace

WallImpacts::WallImpacts(const World& world, double gap) : world_(&world) {
  const DemConfig& cfg = world.config();
  dt_ = cfg.dt;
  gap_steps_ = std::max<std::int64_t>(1, std::llround(gap / cfg.dt));
  first_step_ = world.settle_steps() + std::llround(cfg.skip / cfg.dt);
  inv_mass_ = 1.0 / world.mass();
  const ContactLaw& wl = world.wall_law();
  hertz_coeff_ = hertz_contact_time(wl.m_eff, wl.r_eff, effective_young(cfg.young, cfg.poisson),
                                    1.0);
  biconvex_ = world.biconvex();
  shape_ = biconvex_ ? "biconvex" : "sphere";
  const int n = world.size() > 0 ? world.size() : cfg.particles;  // before insert(): the config's
  tracks_.assign(n, {});
  done_.assign(n, {});
}

void WallImpacts::bind(World& world) {
  world_ = &world;
  world.record_wall_impacts(this);
}

std::string WallImpacts::key() const {
  return "wall_impacts v1 gap_steps=" + std::to_string(gap_steps_) + " first_step=" +
         std::to_string(first_step_);
}

Vec3 WallImpacts::slip_velocity(const Track& s, const DrumState& drum, const Vec3& x,
                                const Vec3& v, const Vec3& w) const {
  return v + cross(w, s.lever) - drum.velocity(x + s.lever);
}

void WallImpacts::particle(int i, std::int64_t step, const DrumState& drum, const Vec3& x,
                           const Vec3& v, const Vec3& w) {
  Track& s = tracks_[i];
  const bool contact = s.contact_now;
  if (s.last_step != step - 1) {
    // A gap in the evaluations seen (the first one, or a restored settled bed): the history is
    // unknown, so an impact needs a whole contact-free gap seen from here on.
    s.in_impact = false;
    s.free_since = kNever;
  } else if (s.in_impact) {
    // Over once the centre moves out of the wall and the wall no longer pushes (the rebound is
    // complete), or at the bound.
    const bool moving_out = dot(v - drum.velocity(x), s.n0) > 0;
    const bool pushing = contact && dot(s.force_now, s.n0) > 0;
    if ((moving_out && !pushing) || step >= s.limit) {
      finish(s, i, step, drum, x, v, w);
    } else {
      s.impulse += (dt_ * inv_mass_) * s.force_now;
      if (contact) {
        s.lever = s.point_now - x;
        const double along = dot(slip_velocity(s, drum, x, v, w), s.slip_dir);
        s.rec.slip_min = std::min(s.rec.slip_min, along / s.rec.slip_before);
      }
    }
  } else if (contact && s.free_since != kNever && step - s.free_since >= gap_steps_) {
    begin(s, i, step, drum, x, v, w);
  }
  if (!s.in_impact) {
    if (contact) s.free_since = kNever;
    else if (s.free_since == kNever) s.free_since = step;
  }
  s.last_step = step;
  s.contact_now = false;
  s.fn_now = 0;
  s.force_now = {};
}

void WallImpacts::begin(Track& s, int i, std::int64_t step, const DrumState& drum, const Vec3& x,
                        const Vec3& v, const Vec3& w) {
  s.in_impact = true;
  s.start = step;
  const Vec3 n = s.normal_now;
  s.n0 = n;
  s.lever = s.point_now - x;
  const Vec3 vc = v - drum.velocity(x);
  const Vec3 vt = tangential(vc, n);
  const Vec3 u = tangential(slip_velocity(s, drum, x, v, w), n);
  const double vt_speed = norm(vt), slip = norm(u);
  s.t0 = vt_speed > 0 ? (1.0 / vt_speed) * vt : slip > 0 ? (1.0 / slip) * u : any_tangent(n);
  s.slip_dir = slip > 0 ? (1.0 / slip) * u : s.t0;
  s.impulse = (dt_ * inv_mass_) * s.force_now;
  WallImpact& r = s.rec;
  r = {};
  r.particle = i;
  r.start_step = step;
  r.t = static_cast<double>(step - world_->settle_steps()) * dt_;
  r.psi = polar_angle(drum.to_drum(s.point_now), world_->config().R);
  r.vn_before = -dot(vc, n);
  r.vt_before = vt_speed;
  r.slip_before = slip;
  r.slip_t_before = dot(u, s.t0);
  r.slip_min = slip > 0 ? 1.0 : 0.0;
  r.axis_angle = biconvex_ ? std::acos(std::min(1.0, std::fabs(dot(body_z(world_->orientation(i)), n))))
                           : NAN;
  const double t_contact = hertz_coeff_ * std::pow(std::max(r.vn_before, 1e-6), -0.2);
  s.limit = step + std::max<std::int64_t>(1, std::llround(kTwoContactTimes * t_contact / dt_));
}

void WallImpacts::finish(Track& s, int i, std::int64_t step, const DrumState& drum, const Vec3& x,
                         const Vec3& v, const Vec3& w) {
  s.in_impact = false;
  WallImpact& r = s.rec;
  const Vec3 vc = v - drum.velocity(x);
  const Vec3 u = tangential(slip_velocity(s, drum, x, v, w), s.n0);
  r.steps = step - s.start;
  r.vn_after = dot(vc, s.n0);
  r.vt_after = dot(vc, s.t0);
  r.vt_cross_after = dot(vc, cross(s.n0, s.t0));
  r.slip_after = norm(u);
  r.slip_t_after = dot(u, s.t0);
  r.impulse_n = dot(s.impulse, s.n0);
  r.impulse_t = dot(s.impulse, s.t0);
  r.sticks = r.slip_min <= 0 ? 1 : 0;
  r.timed_out = step >= s.limit ? 1 : 0;
  if (s.start >= first_step_) done_[i].push_back(r);
}

std::vector<WallImpact> WallImpacts::impacts() const {
  std::vector<WallImpact> all;
  for (const auto& d : done_) all.insert(all.end(), d.begin(), d.end());
  std::sort(all.begin(), all.end(), [](const WallImpact& a, const WallImpact& b) {
    return a.start_step != b.start_step ? a.start_step < b.start_step : a.particle < b.particle;
  });
  return all;
}

void WallImpacts::save(std::string& out) const {
  bin::put(out, static_cast<std::uint64_t>(tracks_.size()));
  for (const Track& s : tracks_) {
    for (std::int64_t v : {s.last_step, s.free_since, s.start, s.limit,
                           static_cast<std::int64_t>(s.in_impact)})
      bin::put(out, v);
    for (const Vec3& v : {s.n0, s.t0, s.slip_dir, s.lever, s.impulse}) bin::put(out, v);
    bin::put(out, s.rec);
  }
  for (const auto& d : done_) bin::put_vec(out, d);
}

namespace {
/// A restored impact record of particle i that started by `step` (axis_angle is NaN for spheres).
void check_restored(const WallImpact& r, std::int64_t i, std::int64_t step) {
  if (r.particle != i) bin::inconsistent("a wall impact of particle " + std::to_string(r.particle) +
                                         " is filed under particle " + std::to_string(i));
  bin::in_range(r.start_step, 0, step, "a wall impact's first step");
  bin::in_range(r.steps, 0, step - r.start_step, "a wall impact's step count");
  for (double v : {r.t, r.psi, r.vn_before, r.vt_before, r.vn_after, r.vt_after, r.vt_cross_after,
                   r.slip_before, r.slip_after, r.slip_t_before, r.slip_t_after, r.slip_min,
                   r.impulse_n, r.impulse_t})
    bin::finite(v, "a wall impact's figure");
  bin::in_range(r.sticks, 0, 1, "a wall impact's stick flag");
  bin::in_range(r.timed_out, 0, 1, "a wall impact's time-out flag");
}
}  // namespace

void WallImpacts::load(const std::string& in, size_t& pos, std::int64_t step) {
  if (bin::get<std::uint64_t>(in, pos) != tracks_.size())
    throw std::runtime_error("checkpoint's wall-impact record has another particle count");
  // The restored step bounds every step the record holds.
  std::vector<Track> tracks(tracks_.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    Track& s = tracks[i];
    for (std::int64_t* v : {&s.last_step, &s.free_since, &s.start, &s.limit})
      *v = bin::get<std::int64_t>(in, pos);
    for (std::int64_t v : {s.last_step, s.free_since})
      if (v != kNever) bin::in_range(v, 0, step, "a wall-impact track's step");
    bin::in_range(s.start, 0, step, "a wall impact's first step");
    bin::in_range(s.limit, 0, std::int64_t{1} << 62, "a wall impact's step bound");
    s.in_impact = bin::get_flag<std::int64_t>(in, pos, "the in-impact");
    for (Vec3* v : {&s.n0, &s.t0, &s.slip_dir, &s.lever, &s.impulse}) {
      *v = bin::get<Vec3>(in, pos);
      for (double c : {v->x, v->y, v->z}) bin::finite(c, "a wall-impact track's vector");
    }
    s.rec = bin::get<WallImpact>(in, pos);
    if (s.in_impact) check_restored(s.rec, static_cast<std::int64_t>(i), step);
  }
  std::vector<std::vector<WallImpact>> done(done_.size());
  for (size_t i = 0; i < done.size(); ++i) {
    done[i] = bin::get_vec<WallImpact>(in, pos);
    for (const WallImpact& r : done[i]) check_restored(r, static_cast<std::int64_t>(i), step);
  }
  tracks_ = std::move(tracks);
  done_ = std::move(done);
}

namespace {
/// The mu in [0, 5] of least RMS of vt_after - max(0, vt_before - mu Q) over the impacts with
/// v_t > min_speed (Q = impulse_n or vn_before): a grid of step 1e-3, then golden-section search
/// in the best cell's neighbours. Returns (mu, RMS).
std::pair<double, double> best_coulomb_mu(const std::vector<WallImpact>& impacts, bool by_vn,
                                          double min_speed) {
  auto rms = [&](double mu) {
    double sq = 0;
    long n = 0;
    for (const WallImpact& r : impacts) {
      if (r.vt_before <= min_speed) continue;
      const double d = r.vt_after - std::max(0.0, r.vt_before - mu * (by_vn ? r.vn_before : r.impulse_n));
      sq += d * d;
      ++n;
    }
    return n > 0 ? std::sqrt(sq / static_cast<double>(n)) : NAN;
  };
  const double step = 1e-3;
  double best = 0, best_rms = rms(0);
  if (!std::isfinite(best_rms)) return {NAN, NAN};
  for (int k = 1; k <= 5000; ++k) {
    const double v = rms(k * step);
    if (v < best_rms) best_rms = v, best = k * step;
  }
  double a = std::max(0.0, best - step), b = best + step;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 30; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (rms(c) < rms(d)) b = d;
    else a = c;
  }
  const double mu = 0.5 * (a + b), v = rms(mu);
  return v < best_rms ? std::pair{mu, v} : std::pair{best, best_rms};
}
}  // namespace

WallImpactStats wall_impact_stats(const std::vector<WallImpact>& impacts, double mu_wall,
                                  double min_speed) {
  WallImpactStats st;
  double sum_vn_after = 0, sum_vn_before = 0, sum_dp = 0, sum_pp = 0, sum_keep = 0, sum_keep2 = 0;
  double sq_coulomb = 0, sq_vt = 0;
  long directed = 0;
  std::vector<const WallImpact*> slipping;
  for (const WallImpact& r : impacts) {
    ++st.impacts;
    if (r.vn_before > 0 && !r.timed_out) {
      ++st.restitution_impacts;
      sum_vn_before += r.vn_before;
      sum_vn_after += r.vn_after;
    }
    if (r.vt_before <= min_speed) continue;
    ++directed;
    const double coulomb = std::max(0.0, r.vt_before - mu_wall * r.impulse_n);
    sq_coulomb += (r.vt_after - coulomb) * (r.vt_after - coulomb);
    sq_vt += r.vt_before * r.vt_before;
    if (r.sticks) {
      ++st.sticking;
      const double keep = r.vt_after / r.vt_before;
      sum_keep += keep;
      sum_keep2 += keep * keep;
    } else {
      ++st.slipping;
      sum_dp += (r.vt_after - r.vt_before) * r.impulse_n;
      sum_pp += r.impulse_n * r.impulse_n;
      slipping.push_back(&r);
    }
  }
  st.restitution = st.restitution_impacts > 0 ? sum_vn_after / sum_vn_before : NAN;
  const double nd = static_cast<double>(directed);
  st.stick_share = directed > 0 ? static_cast<double>(st.sticking) / nd : NAN;
  st.stick_share_se = directed > 0 ? std::sqrt(st.stick_share * (1 - st.stick_share) / nd) : NAN;
  st.mu_eff = sum_pp > 0 ? -sum_dp / sum_pp : NAN;
  st.mu_eff_se = NAN;
  if (st.slipping > 1 && sum_pp > 0) {
    double sq = 0;
    for (const WallImpact* r : slipping) {
      const double res = r->vt_after - r->vt_before + st.mu_eff * r->impulse_n;
      sq += res * res;
    }
    st.mu_eff_se = std::sqrt(sq / static_cast<double>(st.slipping - 1) / sum_pp);
  }
  const double ns = static_cast<double>(st.sticking);
  st.stick_keep = st.sticking > 0 ? sum_keep / ns : NAN;
  st.stick_keep_se =
      st.sticking > 1
          ? std::sqrt(std::max(0.0, sum_keep2 / ns - st.stick_keep * st.stick_keep) / (ns - 1))
          : NAN;
  st.coulomb_rms = directed > 0 ? std::sqrt(sq_coulomb / nd) : NAN;
  st.vt_before_rms = directed > 0 ? std::sqrt(sq_vt / nd) : NAN;
  double sq_fit = 0;
  const double mu = std::isfinite(st.mu_eff) ? st.mu_eff : mu_wall;
  const double keep = std::isfinite(st.stick_keep) ? st.stick_keep : 0.0;
  for (const WallImpact& r : impacts) {
    if (r.vt_before <= min_speed) continue;
    const double fit = std::max(r.vt_before - mu * r.impulse_n, keep * r.vt_before);
    sq_fit += (r.vt_after - fit) * (r.vt_after - fit);
  }
  st.fitted_rms = directed > 0 ? std::sqrt(sq_fit / nd) : NAN;
  std::tie(st.mu_coulomb, st.mu_coulomb_rms) = best_coulomb_mu(impacts, false, min_speed);
  std::tie(st.mu_coulomb_vn, st.mu_coulomb_vn_rms) = best_coulomb_mu(impacts, true, min_speed);
  return st;
}

}  // namespace vibrocoat::dem
